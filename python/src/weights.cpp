// Weights from a point of a morphing space (the n-gon, the tetrahedron, a regular solid) or a CSV record.
#include "multimorph/blend/weights.h"

#include "bindings.h"
#include "multimorph/io/csv.h"

namespace mm::python {

void bind_weights(py::module_& m) {
  m.def(
      "polygon_weights",
      [](int n, py::handle point, const std::string& coordinates, bool clamp) {
        const std::vector<double> p = doubles_from(point, "point", 2);
        SpaceWeights<Vec2> w = polygon_weights(n, Vec2(p[0], p[1]),
                                               {.coordinates = parse_polygon_coordinates(coordinates), .clamp = clamp});
        return to_array(std::move(w.weights));
      },
      py::arg("n"), py::arg("point"), py::kw_only(), py::arg("coordinates") = "wachspress", py::arg("clamp") = false,
      "Weights of n objects (float64 (n,), summing to 1) at a point (x, y) of the regular n-gon morphing space "
      "(object 0 at the top, then counter-clockwise; n = 2: the segment from (0, 1) to (0, -1)), as `blend "
      "--polygon X,Y`. coordinates: wachspress, mean-value or discrete-harmonic; clamp moves a point outside to "
      "the nearest boundary point instead of raising InvalidInput.");
  m.def(
      "tetra_weights",
      [](py::handle point, bool clamp) {
        const std::vector<double> p = doubles_from(point, "point", 3);
        SpaceWeights<Vec3> w = polyhedron_weights(4, Vec3(p[0], p[1], p[2]), {.clamp = clamp});
        return to_array(std::move(w.weights));
      },
      py::arg("point"), py::kw_only(), py::arg("clamp") = false,
      "Weights of 4 objects at a point (x, y, z) of the tetrahedron morphing space (object 0 at (0, 0, 1), 1-3 on "
      "z = -1/3), as `blend --tetra X,Y,Z`.");
  m.def(
      "polyhedron_weights",
      [](int n, py::handle point, const std::string& coordinates, bool clamp) {
        const std::vector<double> p = doubles_from(point, "point", 3);
        SpaceWeights<Vec3> w = polyhedron_weights(
            n, Vec3(p[0], p[1], p[2]), {.coordinates = parse_polyhedron_coordinates(coordinates), .clamp = clamp});
        return to_array(std::move(w.weights));
      },
      py::arg("n"), py::arg("point"), py::kw_only(), py::arg("coordinates") = "wachspress", py::arg("clamp") = false,
      "Weights of n = 4, 6, 8, 12 or 20 objects at a point of the regular solid inscribed in the unit sphere, as "
      "`blend --polyhedron X,Y,Z`. coordinates: wachspress or mean-value.");
  m.def(
      "csv_weights",
      [](const std::filesystem::path& path, int record, const std::vector<std::string>& columns, bool normalize) {
        const DataTable table = read_csv(path);
        return to_array(record_weights(table, record, columns,
                                       {.normalization = normalize ? Normalization::minmax : Normalization::none}));
      },
      py::arg("path"), py::arg("record"), py::arg("columns"), py::kw_only(), py::arg("normalize") = true,
      "One weight per entry of `columns` from record `record` (0-based after the header) of a CSV table, as `blend "
      "--csv FILE --row R --columns ...`: each column min/max normalized over all records unless normalize is False; "
      "\"-\" for no column (weight 0). Raises IoError for a bad file, InvalidInput for an unknown column or record.");
}

}  // namespace mm::python
