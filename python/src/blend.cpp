// Blending a set: blend (double, exact) and Blender (float32, precomputed, a live zero-copy view).
#include "bindings.h"
#include "multimorph/blend/blender.h"
#include "multimorph/blend/weight_source.h"
#include "multimorph/blend/weights.h"
#include "multimorph/core/errors.h"

namespace mm::python {
namespace {

int object_index(const CompatibleSet& set, py::handle which, const char* what) {
  if (py::isinstance<py::str>(which)) return set.index_of(which.cast<std::string>());
  const int i = which.cast<int>();
  if (i < 0 || i >= set.num_objects())
    throw InvalidInput(std::string(what) + " " + std::to_string(i) + " out of range: the set has " +
                       std::to_string(set.num_objects()) + " objects");
  return i;
}

int checked_object(const Blender& b, int i) {
  if (i < 0 || i >= b.num_objects())
    throw InvalidInput("object " + std::to_string(i) + " out of range: the set has " + std::to_string(b.num_objects()) +
                       " objects");
  return i;
}

}  // namespace

BlendOptions blend_options_from(const CompatibleSet& set, const std::string& mode, py::handle base,
                                bool base_weight_counts, const std::string& method, py::handle masks,
                                py::handle inbetweens, const std::string& inbetween_path) {
  BlendOptions o{.mode = parse_blend_mode(mode),
                 .base = object_index(set, base, "base"),
                 .base_weight_counts = base_weight_counts,
                 .masks = {},
                 .method = parse_blend_method(method),
                 .inbetweens = {},
                 .inbetween_path = parse_inbetween_path(inbetween_path)};
  if (!inbetweens.is_none()) {
    if (py::isinstance<py::str>(inbetweens)) throw py::type_error("inbetweens: a list of \"NAME=TARGET@W\" strings");
    for (py::handle b : inbetweens) o.inbetweens.push_back(parse_inbetween(b.cast<std::string>(), set));
    check_inbetweens(set.num_objects(), o.base, o.inbetweens);
  }
  if (!masks.is_none()) {
    o.masks.resize(set.num_objects());
    for (auto [name, mask] : py::reinterpret_borrow<py::dict>(masks)) {
      const int i = object_index(set, name, "mask");
      o.masks[i] = doubles_from(mask, "masks[" + py::str(name).cast<std::string>() + "]", set.num_vertices());
    }
  }
  return o;
}

std::vector<double> weights_from(py::handle weights, const CompatibleSet& set, const BlendOptions& options) {
  const int n = set.num_objects();
  if (weights.is_none()) return std::vector<double>(n, 0.0);
  if (py::isinstance<py::str>(weights))
    return parse_weights(weights.cast<std::string>(), set.names,
                         options.mode == BlendMode::relative ? options.base : -1);
  if (py::isinstance<py::dict>(weights)) {
    std::vector<double> w(n, 0.0);
    for (auto [name, value] : py::reinterpret_borrow<py::dict>(weights))
      w[set.index_of(name.cast<std::string>())] = value.cast<double>();
    return w;
  }
  std::vector<double> w = doubles_from(weights, "weights");
  if (options.mode == BlendMode::relative && static_cast<int>(w.size()) == n - 1)
    return weights_without_base(w, n, options.base);
  if (static_cast<int>(w.size()) != n)
    throw InvalidInput("weights: " + std::to_string(w.size()) + " values for a set of " + std::to_string(n) +
                       " objects" + (options.mode == BlendMode::relative ? " (or " + std::to_string(n - 1) + ")" : ""));
  return w;
}

void bind_blend(py::module_& m) {
  m.def(
      "blend",
      [](const PySet& set, py::handle weights, const std::string& mode, py::handle base, bool base_weight_counts,
         const std::string& method, py::handle masks, py::handle inbetweens, const std::string& inbetween_path) {
        const BlendOptions options =
            blend_options_from(set.set, mode, base, base_weight_counts, method, masks, inbetweens, inbetween_path);
        const std::vector<double> w = weights_from(weights, set.set, options);
        std::vector<Vec3> positions;
        {
          py::gil_scoped_release unlocked;
          positions = blend_positions(set.set, w, options);
        }
        return to_array(std::move(positions));
      },
      py::arg("set"), py::arg("weights") = py::none(), py::kw_only(), py::arg("mode") = "relative", py::arg("base") = 0,
      py::arg("base_weight_counts") = false, py::arg("method") = "linear", py::arg("masks") = py::none(),
      py::arg("inbetweens") = py::none(), py::arg("inbetween_path") = "linear",
      "The blend of a CompatibleSet, float64 (V, 3), exact in double (mm::blend_positions): weight 1 on one target "
      "reproduces it bit for bit. weights: N numbers (relative mode: also N - 1, the base left out), a dict {name: "
      "weight} or a string as on the CLI (\"0.25,0.25,0.5\", \"cube=0.25,G=0.5\"); None: the base. mode: relative "
      "(B + sum w_i (T_i - B)), average (sum w_i T_i / sum w_i) or mean; base: index or name; method: linear or "
      "rigid (rotation-aware); masks: {name: (V,) values in [0, 1]} scaling a target per vertex; inbetweens: "
      "[\"NAME=TARGET@W\", ...], object NAME is TARGET's shape at weight W (the CLI's --inbetween); inbetween_path: "
      "linear or smooth (Catmull-Rom through "
      "them, --inbetween-path). Faces: set.faces.");

  py::class_<Blender>(m, "Blender",
                      "Precomputed float32 blending of one set (mm::Blender) for many weight vectors: set_weights "
                      "updates `positions`, a live, read-only, zero-copy (V, 3) float32 view of the blend.")
      .def(py::init([](const PySet& set, const std::string& mode, py::handle base, bool base_weight_counts,
                       const std::string& method, py::handle masks, py::handle inbetweens,
                       const std::string& inbetween_path, double sparse_fraction) {
             const BlendOptions blend =
                 blend_options_from(set.set, mode, base, base_weight_counts, method, masks, inbetweens, inbetween_path);
             py::gil_scoped_release unlocked;
             return std::make_unique<Blender>(set.set,
                                              BlenderOptions{.blend = blend, .sparse_fraction = sparse_fraction});
           }),
           py::arg("set"), py::kw_only(), py::arg("mode") = "relative", py::arg("base") = 0,
           py::arg("base_weight_counts") = false, py::arg("method") = "linear", py::arg("masks") = py::none(),
           py::arg("inbetweens") = py::none(), py::arg("inbetween_path") = "linear",
           py::arg("sparse_fraction") = BlenderOptions{}.sparse_fraction,
           "Options as blend(); a target moving at most sparse_fraction of the vertices is stored sparse.")
      .def(
          "set_weights",
          [](Blender& b, py::handle weights) {
            // The names are not kept by Blender: a dict or a string needs blend() / the set.
            if (py::isinstance<py::dict>(weights) || py::isinstance<py::str>(weights))
              throw py::type_error("weights: Blender.set_weights takes numbers (N, or N - 1 in relative mode)");
            std::vector<double> w = doubles_from(weights, "weights");
            const BlendOptions& o = b.options().blend;
            if (o.mode == BlendMode::relative && static_cast<int>(w.size()) == b.num_objects() - 1)
              w = weights_without_base(w, b.num_objects(), o.base);
            py::gil_scoped_release unlocked;
            b.set_weights(w);
          },
          py::arg("weights"),
          "Blends with N weights (relative mode: also N - 1, the base left out), interpreted by the options; "
          "`positions` shows the result. Raises InvalidInput for a wrong count or a non-finite weight.")
      .def(
          "set_coefficients",
          [](Blender& b, py::handle coefficients) {
            const std::vector<double> c = doubles_from(coefficients, "coefficients", b.num_objects());
            py::gil_scoped_release unlocked;
            b.set_coefficients(c);
          },
          py::arg("coefficients"), "Blends with N relative-form coefficients directly (the base's entry ignored).")
      .def_property_readonly(
          "positions",
          [](py::object self) {
            const Blender& b = self.cast<const Blender&>();
            py::array_t<float> view({static_cast<py::ssize_t>(b.num_vertices()), py::ssize_t{3}}, b.positions().data(),
                                    self);  // `self` keeps the buffer alive
            view.attr("setflags")(py::arg("write") = false);
            return view;
          },
          "The current blend, float32 (V, 3): a read-only view of the Blender's buffer (no copy), updated in place "
          "by every set_weights; copy it to keep a frame.")
      .def(
          "mesh", [](const Blender& b) { return to_tuple(b.mesh()); }, "The current blend as (V float64, F).")
      .def_property_readonly("num_objects", &Blender::num_objects, "N.")
      .def_property_readonly("num_vertices", &Blender::num_vertices, "V.")
      .def(
          "is_sparse", [](const Blender& b, int i) { return b.is_sparse(checked_object(b, i)); }, py::arg("object"),
          "Whether object i is stored sparse.")
      .def(
          "moved_vertices", [](const Blender& b, int i) { return b.moved_vertices(checked_object(b, i)); },
          py::arg("object"), "How many vertices object i moves.")
      .def_property_readonly("storage_bytes", &Blender::storage_bytes, "Bytes of precomputed data.");
}

}  // namespace mm::python
