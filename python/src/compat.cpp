// make_compatible: N closed genus-0 meshes -> one CompatibleSet, with the options of `multimorph compat`.
#include <limits>

#include "bindings.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/landmarks.h"

namespace mm::python {
namespace {

// Options of one method, None when not given: giving one to the other method is refused, as the CLI does.
struct MethodArgs {
  std::optional<std::string> grid, schedule;
  std::optional<double> crease_angle, max_supermesh;
  std::optional<bool> repair_folds;
  std::optional<int> simplify;
};

CompatMethod method_options(const std::string& method, const MethodArgs& a) {
  const auto refuse = [&](bool given, const char* name, const char* other) {
    if (given) throw InvalidInput(std::string(name) + " applies to method " + other);
  };
  if (method == "overlay") {
    refuse(a.grid.has_value(), "grid", "remesh");
    refuse(a.crease_angle.has_value(), "crease_angle", "remesh");
    refuse(a.repair_folds.has_value(), "repair_folds", "remesh");
    OverlayOptions b;
    if (a.schedule && *a.schedule != "direct" && *a.schedule != "pairwise")
      throw InvalidInput("schedule " + *a.schedule + ": expected direct or pairwise");
    if (a.schedule == "pairwise") b.schedule = OverlaySchedule::pairwise;
    if (a.max_supermesh) b.max_vertices = *a.max_supermesh;
    if (a.simplify)
      b.simplify = {.target_vertices = *a.simplify, .max_error = std::numeric_limits<double>::infinity(), .keep = {}};
    return b;
  }
  if (method != "remesh") throw InvalidInput("method " + method + ": expected remesh or overlay");
  refuse(a.schedule.has_value(), "schedule", "overlay");
  refuse(a.simplify.has_value(), "simplify", "overlay");
  refuse(a.max_supermesh.has_value(), "max_supermesh", "overlay");
  RemeshOptions r;
  if (a.grid) r.grid = parse_grid_spec(*a.grid);
  if (a.crease_angle) r.crease_angle_deg = *a.crease_angle;
  if (a.repair_folds) r.repair_folds = *a.repair_folds;
  return r;
}

OutputFrame output_frame(const std::string& name) {
  if (name == "own") return OutputFrame::Own;
  if (name == "rigid") return OutputFrame::Rigid;
  if (name == "similarity") return OutputFrame::Similarity;
  throw InvalidInput("frame " + name + ": expected own, rigid or similarity");
}

// A landmarks file (as `compat --landmarks`), or one list per input of vertex indices and (x, y, z) points.
std::vector<std::vector<Landmark>> landmarks_from(py::handle obj, const std::vector<std::string>& names) {
  if (obj.is_none()) return {};
  if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__"))
    return read_landmarks(obj.cast<std::filesystem::path>(), names);
  std::vector<std::vector<Landmark>> out;
  for (py::handle list : obj) {
    auto& marks = out.emplace_back();
    for (py::handle mark : list) {
      if (py::isinstance<py::int_>(mark)) {
        marks.emplace_back(mark.cast<int>());
      } else {
        const std::vector<double> p = doubles_from(
            mark, "landmarks[" + std::to_string(out.size() - 1) + "][" + std::to_string(marks.size()) + "]", 3);
        marks.emplace_back(Vec3(p[0], p[1], p[2]));
      }
    }
  }
  return out;
}

}  // namespace

void bind_compat(py::module_& m) {
  m.def(
      "make_compatible",
      [](py::handle meshes, std::optional<std::vector<std::string>> names, const std::string& method,
         std::optional<std::string> grid, std::optional<double> crease_angle, std::optional<bool> repair_folds,
         std::optional<std::string> schedule, std::optional<int> simplify, std::optional<double> max_supermesh,
         const std::string& align, const std::string& frame, py::handle landmarks, bool normalize, bool measure,
         std::optional<double> angle_weight, py::object progress) {
        std::vector<TriMesh> inputs;
        for (py::handle item : meshes) {
          const auto vf = py::reinterpret_borrow<py::sequence>(item);
          const std::string at = "meshes[" + std::to_string(inputs.size()) + "]";
          if (vf.size() != 2) throw py::value_error(at + ": expected a (V, F) pair");
          inputs.push_back(mesh_from(vf[0], vf[1], at + "[0]", at + "[1]"));
        }
        if (names && names->size() != inputs.size())
          throw InvalidInput("names: " + std::to_string(names->size()) + " names for " + std::to_string(inputs.size()) +
                             " meshes");
        const std::vector<std::string> unique = unique_names(names ? *names : std::vector<std::string>(inputs.size()));
        CompatOptions options;
        options.method = method_options(method, {.grid = grid,
                                                 .schedule = schedule,
                                                 .crease_angle = crease_angle,
                                                 .max_supermesh = max_supermesh,
                                                 .repair_folds = repair_folds,
                                                 .simplify = simplify});
        options.align = parse_align_mode(align);
        options.frame = output_frame(frame);
        options.landmarks = landmarks_from(landmarks, unique);
        options.normalize = normalize;
        options.measure = measure;
        options.sphere_map.angle_weight = angle_weight;
        options.progress = progress_from(std::move(progress));
        auto out = std::make_shared<PySet>();
        py::gil_scoped_release unlocked;
        CompatResult made = make_compatible(inputs, unique, options);
        out->set = std::move(made.set);
        out->report = std::move(made.report);
        return out;
      },
      py::arg("meshes"), py::arg("names") = py::none(), py::kw_only(), py::arg("method") = "remesh",
      py::arg("grid") = py::none(), py::arg("crease_angle") = py::none(), py::arg("repair_folds") = py::none(),
      py::arg("schedule") = py::none(), py::arg("simplify") = py::none(), py::arg("max_supermesh") = py::none(),
      py::arg("align") = "auto", py::arg("frame") = "own", py::arg("landmarks") = py::none(),
      py::arg("normalize") = false, py::arg("measure") = true, py::arg("angle_weight") = py::none(),
      py::arg("progress") = py::none(),
      "Makes closed genus-0 meshes compatible (mm::make_compatible, what `multimorph compat` runs): a list of "
      "(V, F) pairs -> a CompatibleSet with .report. names: one per mesh (made unique; default \"object\", "
      "\"object-2\", ...). method \"remesh\" (every input resampled on one sphere grid; grid as on the CLI: "
      "\"ico:L\", \"octa:N\", \"uv:NxM\", \"adaptive:EPS[,max=V]\", default \"adaptive:0.003,max=50000\"; "
      "crease_angle 30; repair_folds True) or \"overlay\" (the exact supermesh; schedule \"direct\"|\"pairwise\", "
      "simplify to about V vertices, max_supermesh); an option of the other method raises InvalidInput. align: "
      "auto, world, principal or none; frame (the CLI's --register): own, rigid or similarity; landmarks: a "
      "landmarks JSON file or one list per mesh of vertex indices and (x, y, z) points; normalize: centre and "
      "scale each output to diagonal 1; measure: compute the distances of the report; angle_weight None: the "
      "method's default. progress(stage, fraction) is called as it goes. Raises TopologyError for an unsuitable "
      "mesh, InvalidInput for bad options, SolverError when a map fails.");
}

}  // namespace mm::python
