// Headless pictures: render a mesh or a blend of a set to an (H, W, 3) uint8 array; images to PNG / JPEG.
#include "multimorph/render/render.h"

#include <cstring>

#include "bindings.h"
#include "multimorph/core/errors.h"

namespace mm::python {
namespace {

// "R,G,B", "#rrggbb" or a sequence of three integers 0..255.
Color color_from(py::handle obj, const char* name) {
  if (py::isinstance<py::str>(obj)) return parse_color(obj.cast<std::string>());
  const std::vector<double> c = doubles_from(obj, name, 3);
  for (double v : c)
    if (!(v >= 0 && v <= 255 && v == static_cast<int>(v)))
      throw InvalidInput(std::string(name) + ": expected three integers 0..255");
  return {static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]), static_cast<std::uint8_t>(c[2])};
}

Image image_from(py::handle obj) {
  if (!py::isinstance<py::array_t<std::uint8_t>>(obj))
    throw py::type_error("image: expected a uint8 array of shape (H, W, 3)");
  const auto a = py::reinterpret_borrow<py::array_t<std::uint8_t>>(obj);
  if (a.ndim() != 3 || a.shape(2) != 3 || a.shape(0) < 1 || a.shape(1) < 1)
    throw py::value_error("image: expected a uint8 array of shape (H, W, 3)");
  Image image(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)));
  const auto r = a.unchecked<3>();
  std::uint8_t* p = image.pixels.data();
  for (py::ssize_t y = 0; y < r.shape(0); ++y)
    for (py::ssize_t x = 0; x < r.shape(1); ++x)
      for (int c = 0; c < 3; ++c) *p++ = r(y, x, c);
  return image;
}

py::array_t<std::uint8_t> to_array(Image&& image) {
  const std::vector<py::ssize_t> shape = {image.height, image.width, 3};
  auto* heap = new std::vector<std::uint8_t>(std::move(image.pixels));
  py::capsule base(heap, [](void* p) { delete static_cast<std::vector<std::uint8_t>*>(p); });
  return py::array_t<std::uint8_t>(shape, heap->data(), base);
}

}  // namespace

void bind_render(py::module_& m) {
  const RenderOptions d;
  m.def(
      "render",
      [](py::object source, py::object F, py::handle weights, const std::string& mode, py::handle base,
         const std::string& method, py::handle masks, int width, int height, double azimuth, double elevation,
         double fov, double margin, py::handle color, py::handle background, bool wireframe, py::handle wire_color,
         double wire_width, double crease_angle, int supersample, py::object overlay, py::handle overlay_color,
         int threads) {
        TriMesh mesh;
        if (py::isinstance<PySet>(source)) {
          if (!F.is_none()) throw py::type_error("render(set, ...): F applies to render(V, F)");
          const PySet& set = source.cast<const PySet&>();
          const BlendOptions options = blend_options_from(set.set, mode, base, false, method, masks);
          const std::vector<double> w = weights_from(weights, set.set, options);
          py::gil_scoped_release unlocked;
          mesh = blend(set.set, w, options);
        } else {
          if (F.is_none()) throw py::type_error("render: give (V, F) or a CompatibleSet");
          if (!weights.is_none() || !masks.is_none())
            throw py::type_error("render(V, F): weights and masks need a set");
          mesh = mesh_from(source, F);
        }
        TriMesh over;
        if (!overlay.is_none()) {
          const auto vf = py::reinterpret_borrow<py::sequence>(overlay);
          if (vf.size() != 2) throw py::value_error("overlay: expected a (V, F) pair");
          over = mesh_from(vf[0], vf[1], "overlay[0]", "overlay[1]");
        }
        RenderOptions o{.width = width,
                        .height = height,
                        .azimuth_deg = azimuth,
                        .elevation_deg = elevation,
                        .fov_deg = fov,
                        .margin = margin,
                        .color = color_from(color, "color"),
                        .overlay_color = color_from(overlay_color, "overlay_color"),
                        .background = color_from(background, "background"),
                        .wireframe = wireframe,
                        .wire_color = color_from(wire_color, "wire_color"),
                        .wire_width_px = wire_width,
                        .crease_angle_deg = crease_angle,
                        .supersample = supersample,
                        .threads = threads};
        Image image;
        {
          py::gil_scoped_release unlocked;
          image = render(mesh, o, overlay.is_none() ? nullptr : &over);
        }
        return to_array(std::move(image));
      },
      py::arg("source"), py::arg("F") = py::none(), py::kw_only(), py::arg("weights") = py::none(),
      py::arg("mode") = "relative", py::arg("base") = 0, py::arg("method") = "linear", py::arg("masks") = py::none(),
      py::arg("width") = d.width, py::arg("height") = d.height, py::arg("azimuth") = d.azimuth_deg,
      py::arg("elevation") = d.elevation_deg, py::arg("fov") = d.fov_deg, py::arg("margin") = d.margin,
      py::arg("color") = py::make_tuple(d.color.r, d.color.g, d.color.b),
      py::arg("background") = py::make_tuple(d.background.r, d.background.g, d.background.b),
      py::arg("wireframe") = d.wireframe,
      py::arg("wire_color") = py::make_tuple(d.wire_color.r, d.wire_color.g, d.wire_color.b),
      py::arg("wire_width") = d.wire_width_px, py::arg("crease_angle") = d.crease_angle_deg,
      py::arg("supersample") = d.supersample, py::arg("overlay") = py::none(),
      py::arg("overlay_color") = py::make_tuple(d.overlay_color.r, d.overlay_color.g, d.overlay_color.b),
      py::arg("threads") = d.threads,
      "A headless, deterministic picture (mm::render, as `multimorph render`): render(V, F, ...) of a mesh, or "
      "render(set, weights=..., mode=..., base=..., method=...) of a blend (as blend()). Returns uint8 (H, W, 3) "
      "RGB, rows top to bottom. Camera: azimuth about +y (0 looks along -z), elevation, vertical fov (degrees). "
      "Colours: (r, g, b), \"R,G,B\" or \"#rrggbb\". overlay: a second (V, F) drawn in overlay_color. Raises "
      "TopologyError for a mesh without triangles or non-finite positions, InvalidInput for bad options.");
  m.def(
      "write_image",
      [](const std::filesystem::path& path, py::handle image) {
        const Image im = image_from(image);
        py::gil_scoped_release unlocked;
        write_image(path, im);
      },
      py::arg("path"), py::arg("image"),
      "Writes a uint8 (H, W, 3) image atomically as PNG or JPEG, by the extension (.png, .jpg, .jpeg).");
  m.def(
      "encode_png", [](py::handle image) { return py::bytes(encode_png(image_from(image))); }, py::arg("image"),
      "The PNG bytes of a uint8 (H, W, 3) image (deterministic: same image, same bytes).");
}

}  // namespace mm::python
