// Sphere maps: sphere_map and its exact bijectivity check.
#include "bindings.h"
#include "multimorph/core/errors.h"

namespace mm::python {
namespace {

StretchEnergy parse_energy(const std::string& name) {
  if (name == "area_and_angle") return StretchEnergy::AreaAndAngle;
  if (name == "symmetric_dirichlet") return StretchEnergy::SymmetricDirichlet;
  throw InvalidInput("energy " + name + ": expected area_and_angle or symmetric_dirichlet");
}

}  // namespace

void bind_param(py::module_& m) {
  const SphereMapOptions defaults;
  m.def(
      "sphere_map",
      [](py::handle V, py::handle F, const std::string& method, bool area_balance, const std::string& energy,
         std::optional<double> angle_weight, int max_iterations, double tolerance, py::object progress) {
        const TriMesh mesh = mesh_from(V, F);
        SphereMapOptions options{.method = parse_sphere_map_method(method),
                                 .area_balance = area_balance,
                                 .energy = parse_energy(energy),
                                 .angle_weight = angle_weight,
                                 .max_iterations = max_iterations,
                                 .tolerance = tolerance,
                                 .progress = progress_from(std::move(progress)),
                                 .targets = {}};
        SphereMap map;
        {
          py::gil_scoped_release unlocked;
          map = sphere_map(mesh, options);
        }
        py::dict report = to_dict(map.report);
        return py::make_tuple(to_array(std::move(map.directions)), report);
      },
      py::arg("V"), py::arg("F"), py::kw_only(), py::arg("method") = "auto",
      py::arg("area_balance") = defaults.area_balance, py::arg("energy") = "area_and_angle",
      py::arg("angle_weight") = py::none(), py::arg("max_iterations") = defaults.max_iterations,
      py::arg("tolerance") = defaults.tolerance, py::arg("progress") = py::none(),
      "The spherical map of a closed genus-0 mesh (mm::sphere_map): returns (U, report), U float64 (n, 3) unit "
      "vectors such that the triangles tile the sphere exactly once, report a dict (method, fallback_reason, "
      "mean_log_area_ratio, min/max_area_ratio, mean_qc, max_qc, sweeps, energy, stage_seconds, ...). method: auto, "
      "conformal, tutte or progressive; energy: area_and_angle or symmetric_dirichlet; angle_weight None: 0.1. "
      "progress(stage, fraction) is called as it goes. Raises TopologyError for an unsuitable mesh, SolverError when "
      "the numerics fail.");
  m.def(
      "check_sphere_map",
      [](py::handle F, py::handle U) {
        const std::vector<Tri> triangles = triangles_from(F, "F");
        const std::vector<Vec3> directions = positions_from(U, "U");
        for (const Tri& t : triangles)
          for (int v : t)
            if (v < 0 || v >= static_cast<int>(directions.size()))
              throw InvalidInput("F: vertex index " + std::to_string(v) + " outside U's " +
                                 std::to_string(directions.size()) + " rows");
        const BijectivityCheck c = check_sphere_map(triangles, directions);
        py::dict d;
        d["flipped"] = c.flipped, d["degenerate"] = c.degenerate, d["total_area"] = c.total_area;
        d["bijective"] = c.bijective();
        return d;
      },
      py::arg("F"), py::arg("U"),
      "The exact bijectivity test of a sphere map (mm::check_sphere_map): a dict of flipped and degenerate triangle "
      "counts, total_area (4 pi for a bijective map) and bijective.");
}

}  // namespace mm::python
