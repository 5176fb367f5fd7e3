// Mesh files: read_mesh, write_mesh and the bytes of a mesh (encode_mesh).
#include "bindings.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/io/write_mesh.h"

namespace mm::python {
namespace {

WriteOptions write_options(const std::string& format, bool ascii, std::optional<double> crease_angle,
                           const std::string& name) {
  return {.format = format, .ascii = ascii, .crease_angle_deg = crease_angle, .name = name};
}

}  // namespace

void bind_io(py::module_& m) {
  m.def(
      "read_mesh",
      [](const std::filesystem::path& path, double weld) {
        TriMesh mesh;
        {
          py::gil_scoped_release unlocked;
          mesh = read_mesh(path, nullptr, {.weld_tolerance = weld});
        }
        return to_tuple(std::move(mesh));
      },
      py::arg("path"), py::kw_only(), py::arg("weld") = ReadOptions{}.weld_tolerance,
      "Reads a mesh file (OBJ, PLY, OFF, STL, VRML, ASE natively; every other format Assimp knows in a child "
      "process) and returns (V, F): float64 (n, 3) positions, int32 (m, 3) triangles. weld >= 0 welds vertices "
      "closer than weld x the bounding-box diagonal. Raises IoError for a missing, unreadable or malformed file.");
  m.def(
      "write_mesh",
      [](const std::filesystem::path& path, py::handle V, py::handle F, const std::string& format, bool ascii,
         std::optional<double> crease_angle, const std::string& name) {
        const TriMesh mesh = mesh_from(V, F);
        py::gil_scoped_release unlocked;
        write_mesh(path, mesh, write_options(format, ascii, crease_angle, name));
      },
      py::arg("path"), py::arg("V"), py::arg("F"), py::kw_only(), py::arg("format") = "", py::arg("ascii") = false,
      py::arg("crease_angle") = py::none(), py::arg("name") = "",
      "Writes a mesh atomically: OBJ, PLY, OFF, STL, glTF (.gltf/.glb) or VRML, by `format` or the extension. Text "
      "formats and PLY keep every double exactly. crease_angle (degrees) adds normals, sharp across edges sharper "
      "than it. Raises InvalidInput for an index out of range, IoError for an unknown format or a failed write.");
  m.def(
      "encode_mesh",
      [](py::handle V, py::handle F, const std::string& format, bool ascii, std::optional<double> crease_angle,
         const std::string& name) {
        const TriMesh mesh = mesh_from(V, F);
        std::string bytes;
        {
          py::gil_scoped_release unlocked;
          bytes = encode_mesh(mesh, write_options(format, ascii, crease_angle, name));
        }
        return py::bytes(bytes);
      },
      py::arg("V"), py::arg("F"), py::kw_only(), py::arg("format"), py::arg("ascii") = false,
      py::arg("crease_angle") = py::none(), py::arg("name") = "",
      "The bytes write_mesh would write in `format` (\"obj\", \"ply\", \"off\", \"stl\", \"gltf\", \"glb\", \"wrl\").");
  m.def("readable_formats", &readable_formats, "Extensions (lower case, no dot) read_mesh accepts.");
  m.def("writable_formats", &writable_formats, "Formats write_mesh accepts.");
}

}  // namespace mm::python
