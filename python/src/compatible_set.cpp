// CompatibleSet: N shapes of one connectivity, and its set file (set.glb) in and out.
#include <cstring>

#include "bindings.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/read_set.h"
#include "multimorph/io/set_gltf.h"

namespace mm::python {
namespace {

// (N, V, 3) float64, or a sequence of N (V, 3) arrays.
std::vector<std::vector<Vec3>> shapes_from(py::handle obj) {
  std::vector<std::vector<Vec3>> shapes;
  if (py::isinstance<py::array>(obj) && py::reinterpret_borrow<py::array>(obj).ndim() != 3) {
    const auto a = py::reinterpret_borrow<py::array>(obj);
    throw py::value_error("positions: expected a float64 array of shape (N, V, 3), got " + std::to_string(a.ndim()) +
                          " dimensions");
  }
  for (py::handle shape : obj)
    shapes.push_back(positions_from(shape, "positions[" + std::to_string(shapes.size()) + "]"));
  return shapes;
}

}  // namespace

void bind_set(py::module_& m) {
  py::class_<PySet, std::shared_ptr<PySet>>(
      m, "CompatibleSet",
      "N meshes with one connectivity and vertex-to-vertex correspondence (mm::CompatibleSet): what "
      "make_compatible makes and blend, Blender and write_animation use.")
      .def(py::init([](std::vector<std::string> names, py::handle faces, py::handle positions) {
             std::vector<std::vector<Vec3>> shapes = shapes_from(positions);
             std::vector<Tri> triangles = triangles_from(faces, "faces");
             std::vector<TriMesh> meshes;
             for (auto& s : shapes) meshes.push_back({std::move(s), triangles});
             return std::make_shared<PySet>(PySet{make_compatible_set(meshes, names), std::nullopt});
           }),
           py::arg("names"), py::arg("faces"), py::arg("positions"),
           "A set from N names, the shared (m, 3) faces and (N, V, 3) float64 positions (or N (V, 3) arrays). "
           "Raises InvalidInput when the counts do not match or an index is out of range.")
      .def_property_readonly(
          "names", [](const PySet& s) { return s.set.names; }, "The N object names.")
      .def_property_readonly(
          "faces", [](const PySet& s) { return to_array(std::vector<Tri>(s.set.triangles)); },
          "The shared triangles, int32 (m, 3), counter-clockwise seen from outside (a copy).")
      .def_property_readonly(
          "positions",
          [](const PySet& s) {
            py::array_t<double> out(std::vector<py::ssize_t>{s.set.num_objects(), s.set.num_vertices(), 3});
            double* p = out.mutable_data();
            for (const auto& shape : s.set.shapes) {
              std::memcpy(p, static_cast<const void*>(shape.data()), shape.size() * sizeof(Vec3));
              p += 3 * shape.size();
            }
            return out;
          },
          "All shapes, float64 (N, V, 3): vertex i of every shape corresponds (a copy).")
      .def_property_readonly(
          "report",
          [](const PySet& s) -> py::object {
            if (!s.report) return py::none();
            return to_dict(*s.report);
          },
          "make_compatible's report as a dict (method, grid, vertices, faces, inputs: one dict per input with "
          "sphere_map, registration, hausdorff, rms, ...; stage_seconds), or None for a set made otherwise.")
      .def_property_readonly(
          "num_objects", [](const PySet& s) { return s.set.num_objects(); }, "N.")
      .def_property_readonly(
          "num_vertices", [](const PySet& s) { return s.set.num_vertices(); }, "V, the vertices of each shape.")
      .def("__len__", [](const PySet& s) { return s.set.num_objects(); })
      .def(
          "mesh",
          [](const PySet& s, py::object which) {
            const int i =
                py::isinstance<py::str>(which) ? s.set.index_of(which.cast<std::string>()) : which.cast<int>();
            if (i < 0 || i >= s.set.num_objects())
              throw InvalidInput("object " + std::to_string(i) + " out of range: the set has " +
                                 std::to_string(s.set.num_objects()));
            return to_tuple(s.set.mesh(i));
          },
          py::arg("object"), "Object i (an index or a name) as (V, F).")
      .def(
          "index_of", [](const PySet& s, const std::string& name) { return s.set.index_of(name); }, py::arg("name"),
          "The index of the object named `name`. Raises InvalidInput when there is none.")
      .def("__repr__", [](const PySet& s) {
        std::string names;
        for (const auto& n : s.set.names) names += (names.empty() ? "" : ", ") + n;
        return "<multimorph.CompatibleSet of " + std::to_string(s.set.num_objects()) + " objects (" + names + "), " +
               std::to_string(s.set.num_vertices()) + " vertices, " + std::to_string(s.set.triangles.size()) +
               " faces>";
      });

  m.def(
      "read_set",
      [](py::object paths, double weld) {
        std::vector<std::filesystem::path> inputs;
        if (py::isinstance<py::str>(paths) || py::hasattr(paths, "__fspath__"))
          inputs.push_back(paths.cast<std::filesystem::path>());
        else
          inputs = paths.cast<std::vector<std::filesystem::path>>();
        auto out = std::make_shared<PySet>();
        py::gil_scoped_release unlocked;
        out->set = read_set(inputs, {.weld_tolerance = weld});
        return out;
      },
      py::arg("paths"), py::kw_only(), py::arg("weld") = ReadOptions{}.weld_tolerance,
      "A CompatibleSet from one set file (.glb / .gltf, as write_set and `multimorph compat` write) or from a list "
      "of mesh files of one connectivity (objects named after the file stems). Raises IoError for a file problem, "
      "TopologyError when the meshes are not one connectivity.");
  m.def(
      "write_set",
      [](const std::filesystem::path& path, const PySet& set, bool sparse_targets) {
        py::gil_scoped_release unlocked;
        write_set_glb(path, set.set, {.sparse_targets = sparse_targets});
      },
      py::arg("path"), py::arg("set"), py::kw_only(), py::arg("sparse_targets") = true,
      "Writes the set as one glTF binary (set.glb: object 0 the base, the others morph targets; positions stored "
      "float32), atomically. Raises IoError when it cannot be written.");
  m.def(
      "encode_set",
      [](const PySet& set, bool sparse_targets) {
        std::string bytes;
        {
          py::gil_scoped_release unlocked;
          bytes = encode_set_glb(set.set, {.sparse_targets = sparse_targets});
        }
        return py::bytes(bytes);
      },
      py::arg("set"), py::kw_only(), py::arg("sparse_targets") = true, "The bytes write_set writes.");
}

}  // namespace mm::python
