#include "image_options.h"

#include "multimorph/core/errors.h"
#include "set_input.h"

namespace mm::cli {

void add_image_options(CLI::App& cmd, ImageArgs& a, const std::string& size_help) {
  cmd.add_option("--size", a.size, size_help);
  cmd.add_option("--view", a.view, "Camera azimuth,elevation in degrees (y up; 0,0 looks along -z)")
      ->capture_default_str();
  cmd.add_flag("--wireframe", a.wireframe, "Draw the triangle edges over the shading");
  cmd.add_option("--color", a.color, "Mesh colour R,G,B (0-255) or #rrggbb");
  cmd.add_option("--background", a.background, "Background colour R,G,B or #rrggbb (default white)");
  cmd.add_option("--wire-color", a.wire_color, "Wireframe colour R,G,B or #rrggbb");
  cmd.add_option("--crease", a.crease, "Crease angle in degrees: sharper edges shade flat")->capture_default_str();
  cmd.add_option("--supersample", a.supersample, "S x S samples per pixel, 1..4; 0: 2 up to one megapixel, else 1")
      ->check(CLI::Range(0, 4))
      ->capture_default_str();
}

std::pair<int, int> parse_size(const std::string& text) {
  const size_t x = text.find_first_of("xX");
  const std::string bad = "--size expects WxH (positive integers, e.g. 1920x1080), got '" + text + "'";
  if (x == std::string::npos) throw InvalidInput(bad);
  try {
    size_t u1 = 0, u2 = 0;
    const int w = std::stoi(text.substr(0, x), &u1), h = std::stoi(text.substr(x + 1), &u2);
    if (u1 != x || u2 != text.size() - x - 1 || w < 1 || h < 1 || w > 16384 || h > 16384) throw InvalidInput(bad);
    return {w, h};
  } catch (const std::logic_error&) {
    throw InvalidInput(bad);
  }
}

RenderOptions render_options(const ImageArgs& a, int width, int height) {
  RenderOptions ro;
  std::tie(ro.width, ro.height) = a.size.empty() ? std::pair{width, height} : parse_size(a.size);
  const auto view = parse_point(a.view, 2, "--view");
  ro.azimuth_deg = view[0];
  ro.elevation_deg = view[1];
  if (!a.color.empty()) ro.color = parse_color(a.color);
  if (!a.background.empty()) ro.background = parse_color(a.background);
  if (!a.wire_color.empty()) ro.wire_color = parse_color(a.wire_color);
  ro.wireframe = a.wireframe;
  ro.crease_angle_deg = a.crease;
  ro.supersample = a.supersample;
  (void)fit_camera({}, ro);  // option errors before any file is read
  return ro;
}

}  // namespace mm::cli
