// multimorph render IN... -o OUT.png [--size WxH] [--view AZ,EL] [--wireframe] [--color C]
//   [--background C] [--overlay MESH] [--weights W | --polygon X,Y] [--sheet polygon|pairs --grid K]
#include <cstdio>
#include <sstream>

#include "cli.h"
#include "multimorph/blend/blend.h"
#include "multimorph/blend/weights.h"
#include "multimorph/core/errors.h"
#include "multimorph/render/contact_sheet.h"
#include "multimorph/render/image.h"
#include "multimorph/render/render.h"
#include "set_input.h"

namespace mm::cli {
namespace {

namespace fs = std::filesystem;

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

}  // namespace

void add_render_command(CLI::App& app, int& result) {
  struct Options {
    std::vector<std::string> inputs;
    std::string output, size, view = "30,20", color, background, overlay, overlay_color, wire_color;
    bool wireframe = false;
    double crease = 30.0;
    int supersample = 0;
    std::string mode = "relative", base, weights, polygon, coords;
    bool clamp = false;
    std::string sheet;
    int grid = 5;
    bool no_labels = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("render", "Render a mesh, a blend of a set, or a contact sheet of a set to PNG (headless)");
  cmd->add_option("inputs", opt->inputs, "A mesh file, or a set (.glb from 'compat', or compatible mesh files)")->required();
  cmd->add_option("-o,--output", opt->output, "Output PNG file")->required();
  cmd->add_option("--size", opt->size, "Image size WxH (default 800x600; a sheet's tile, default 256x256)");
  cmd->add_option("--view", opt->view, "Camera azimuth,elevation in degrees (y up; 0,0 looks along -z)")->capture_default_str();
  cmd->add_flag("--wireframe", opt->wireframe, "Draw the triangle edges over the shading");
  cmd->add_option("--color", opt->color, "Mesh colour R,G,B (0-255) or #rrggbb");
  cmd->add_option("--background", opt->background, "Background colour R,G,B or #rrggbb (default white)");
  cmd->add_option("--wire-color", opt->wire_color, "Wireframe colour R,G,B or #rrggbb");
  cmd->add_option("--overlay", opt->overlay, "A second mesh drawn in another colour (e.g. the original over its remesh)");
  cmd->add_option("--overlay-color", opt->overlay_color, "Overlay colour R,G,B or #rrggbb");
  cmd->add_option("--crease", opt->crease, "Crease angle in degrees: sharper edges shade flat")->capture_default_str();
  cmd->add_option("--supersample", opt->supersample, "S x S samples per pixel, 1..4; 0: 2 up to one megapixel, else 1")->check(CLI::Range(0, 4))->capture_default_str();
  cmd->add_option("--mode", opt->mode, "Blend mode for a set: relative, average, mean")
      ->check(CLI::IsMember({"relative", "average", "mean"}))
      ->capture_default_str();
  cmd->add_option("--base", opt->base, "Base object by name (relative mode; default: the first)");
  auto* w = cmd->add_option("--weights", opt->weights, "Set: weights by position '0.25,0.25,0.5' or by name 'cube=0.25,G=0.5'");
  auto* p = cmd->add_option("--polygon", opt->polygon, "Set: point X,Y of the regular n-gon morphing space");
  cmd->add_option("--coords", opt->coords, "Polygon coordinates: wachspress (default), mean-value, discrete-harmonic");
  cmd->add_flag("--clamp", opt->clamp, "Move a --polygon point outside the space to its nearest boundary point");
  auto* s = cmd->add_option("--sheet", opt->sheet, "Contact sheet of a set: polygon (the n-gon space) or pairs (a row per pair)")
                ->check(CLI::IsMember({"polygon", "pairs"}));
  cmd->add_option("--grid", opt->grid, "Sheet: polygon K x K cells, pairs K steps")->capture_default_str();
  cmd->add_flag("--no-labels", opt->no_labels, "Sheet: no weights printed on the tiles");
  w->excludes(p);
  s->excludes(w)->excludes(p);

  cmd->callback([opt, &result] {
    std::vector<fs::path> inputs(opt->inputs.begin(), opt->inputs.end());
    if (!opt->overlay.empty()) inputs.push_back(opt->overlay);
    refuse_overwriting_inputs(opt->output, inputs);
    const bool sheet = !opt->sheet.empty();
    RenderOptions ro;
    if (!opt->size.empty()) std::tie(ro.width, ro.height) = parse_size(opt->size);
    else if (sheet) ro.width = ro.height = 256;
    const auto view = parse_point(opt->view, 2, "--view");
    ro.azimuth_deg = view[0];
    ro.elevation_deg = view[1];
    if (!opt->color.empty()) ro.color = parse_color(opt->color);
    if (!opt->background.empty()) ro.background = parse_color(opt->background);
    if (!opt->overlay_color.empty()) ro.overlay_color = parse_color(opt->overlay_color);
    if (!opt->wire_color.empty()) ro.wire_color = parse_color(opt->wire_color);
    ro.wireframe = opt->wireframe;
    ro.crease_angle_deg = opt->crease;
    ro.supersample = opt->supersample;
    (void)fit_camera({}, ro);  // option errors before any file is read

    const bool is_set = opt->inputs.size() > 1 || is_gltf(opt->inputs[0]);
    const bool have_weights = !opt->weights.empty() || !opt->polygon.empty();
    if (!is_set && (have_weights || sheet))
      throw InvalidInput("--weights, --polygon and --sheet need a set (a .glb or several compatible meshes)");
    if (!opt->coords.empty() && opt->polygon.empty() && opt->sheet != "polygon")
      throw InvalidInput("--coords applies to --polygon and --sheet polygon");
    if (opt->clamp && opt->polygon.empty()) throw InvalidInput("--clamp applies to --polygon");
    if (sheet && !opt->overlay.empty()) throw InvalidInput("--overlay does not apply to a sheet");

    if (!is_set) {
      const TriMesh mesh = load_mesh(opt->inputs[0]);
      TriMesh overlay;
      if (!opt->overlay.empty()) overlay = load_mesh(opt->overlay);
      const Image image = render(mesh, ro, opt->overlay.empty() ? nullptr : &overlay);
      write_png(opt->output, image);
      std::printf("wrote %s (%dx%d, %d faces%s)\n", opt->output.c_str(), image.width, image.height, mesh.num_faces(),
                  opt->overlay.empty() ? "" : (", overlay " + std::to_string(overlay.num_faces()) + " faces").c_str());
      result = kOk;
      return;
    }

    const CompatibleSet set = load_set(opt->inputs);
    const int n = set.num_objects();
    BlendOptions bo;
    bo.mode = parse_blend_mode(opt->mode);
    bo.base = opt->base.empty() ? 0 : set.index_of(opt->base);
    if (sheet) {
      SheetOptions so{.tile = ro, .grid = opt->grid, .blend = bo, .labels = !opt->no_labels};
      if (!opt->coords.empty()) so.coordinates = parse_polygon_coordinates(opt->coords);
      const Image image = opt->sheet == "polygon" ? polygon_sheet(set, so) : pairs_sheet(set, so);
      write_png(opt->output, image);
      std::printf("wrote %s (%s sheet of %d objects, %dx%d)\n", opt->output.c_str(), opt->sheet.c_str(), n, image.width,
                  image.height);
      result = kOk;
      return;
    }
    std::vector<double> weights(n, 0.0);
    if (!opt->weights.empty()) {
      weights = parse_weights(opt->weights, set.names, bo.mode == BlendMode::relative ? bo.base : -1);
    } else if (!opt->polygon.empty()) {
      const auto xy = parse_point(opt->polygon, 2, "--polygon");
      MorphingSpaceOptions mo{.clamp = opt->clamp};
      if (!opt->coords.empty()) mo.coordinates = parse_polygon_coordinates(opt->coords);
      weights = polygon_weights(n, {xy[0], xy[1]}, mo).weights;
    } else if (bo.mode != BlendMode::mean) {
      weights[bo.base] = 1.0;  // no weights: the base object
    }
    TriMesh overlay;
    if (!opt->overlay.empty()) overlay = load_mesh(opt->overlay);
    const TriMesh mesh = blend(set, weights, bo);
    const Image image = render(mesh, ro, opt->overlay.empty() ? nullptr : &overlay);
    write_png(opt->output, image);
    std::string line = "weights (" + to_string(bo.mode) + "):";
    for (int i = 0; i < n; ++i) line += " " + set.names[i] + "=" + fmt(weights[i]);
    std::printf("%s\nwrote %s (%dx%d, %d faces)\n", line.c_str(), opt->output.c_str(), image.width, image.height,
                mesh.num_faces());
    result = kOk;
  });
}

}  // namespace mm::cli
