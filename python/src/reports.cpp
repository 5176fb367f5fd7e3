// The library's reports as dicts, keyed by the C++ member names (fractions stay fractions, as in C++;
// the CLI's report.json prints some of them as percent).
#include "bindings.h"
#include "multimorph/compat/make_compatible.h"

namespace mm::python {
namespace {

using python::to_dict;  // the public overloads beside these

py::dict stage_seconds(const std::vector<std::pair<std::string, double>>& stages) {
  py::dict d;  // insertion-ordered: the stages in the order they ran
  for (const auto& [stage, seconds] : stages) d[py::str(stage)] = seconds;
  return d;
}

py::dict to_dict(const Similarity& s) {
  py::list rotation;
  for (int i = 0; i < 3; ++i) rotation.append(py::make_tuple(s.rotation(i, 0), s.rotation(i, 1), s.rotation(i, 2)));
  py::dict d;
  d["rotation"] = rotation, d["angle_deg"] = s.angle_deg(), d["scale"] = s.scale;
  d["translation"] = py::make_tuple(s.translation.x(), s.translation.y(), s.translation.z());
  return d;
}

py::dict to_dict(const InputRegistration& g) {
  py::dict d;
  d["reference"] = g.reference, d["to_reference"] = to_dict(g.to_reference);
  d["orientation_deg"] = g.orientation_deg, d["orientation_score"] = g.orientation_score;
  d["runner_up_score"] = g.runner_up_score, d["alike"] = g.alike, d["registered"] = g.registered;
  d["untangled"] = g.untangled;
  d["kept_because"] = g.kept_because, d["targets_folded"] = g.targets_folded;
  d["distortion_ratio"] = g.distortion_ratio, d["residual_before"] = g.residual_before;
  d["residual"] = g.residual, d["seconds"] = g.seconds;
  return d;
}

py::dict to_dict(const SimplifyReport& s) {
  py::dict d;
  d["vertices_before"] = s.vertices_before, d["vertices_after"] = s.vertices_after, d["worst_error"] = s.worst_error;
  return d;
}

py::dict to_dict(const CompatInputReport& in) {
  py::dict d;
  d["name"] = in.name, d["input_vertices"] = in.input_vertices, d["input_faces"] = in.input_faces;
  d["reoriented"] = in.reoriented, d["landmark_vertices"] = in.landmark_vertices;
  d["sphere_map"] = to_dict(in.sphere_map), d["registration"] = to_dict(in.registration);
  d["landmark_error_deg"] = in.landmark_error_deg, d["landmark_error"] = in.landmark_error;
  d["landmark_distortion"] = in.landmark_distortion, d["to_first"] = to_dict(in.to_first);
  d["hausdorff"] = in.hausdorff, d["rms"] = in.rms;
  d["max_normal_deviation_deg"] = in.max_normal_deviation_deg;
  d["mean_normal_deviation_deg"] = in.mean_normal_deviation_deg;
  d["folded_faces"] = in.folded_faces, d["folded_area_fraction"] = in.folded_area_fraction;
  d["folded_before_repair"] = in.folded_before_repair, d["repair_moves"] = in.repair_moves;
  py::dict follow;
  follow["matched"] = in.follow.matched, follow["reached"] = in.follow.reached;
  d["follow_reference"] = follow;
  py::dict meet;
  meet["matched"] = in.meet.matched, meet["reached"] = in.meet.reached;
  d["meet_stuck"] = meet;
  py::dict creases;
  creases["sharp_edges"] = in.creases.sharp_edges, creases["creases"] = in.creases.creases;
  creases["rejected_creases"] = in.creases.rejected_creases, creases["crossings"] = in.creases.crossings;
  creases["snapped"] = in.creases.snapped;
  d["creases"] = creases, d["stage_seconds"] = stage_seconds(in.stage_seconds);
  return d;
}

}  // namespace

py::dict to_dict(const SphereMapReport& r) {
  py::dict d;
  d["method"] = r.method, d["fallback_reason"] = r.fallback_reason;
  d["flips_before_repair"] = r.flips_before_repair, d["mean_log_area_ratio"] = r.mean_log_area_ratio;
  d["min_area_ratio"] = r.min_area_ratio, d["max_area_ratio"] = r.max_area_ratio;
  d["mean_qc"] = r.mean_qc, d["max_qc"] = r.max_qc, d["min_spherical_area"] = r.min_spherical_area;
  d["sweeps"] = r.sweeps, d["energy"] = r.energy, d["target_rms"] = r.target_rms;
  d["stage_seconds"] = stage_seconds(r.stage_seconds);
  return d;
}

py::dict to_dict(const CompatReport& r) {
  py::dict d;
  d["method"] = r.method, d["grid"] = r.grid, d["schedule"] = r.schedule;
  py::list passes;
  for (const OverlayPass& p : r.passes) {
    py::dict pass;
    pass["merges"] = p.merges, pass["vertices"] = p.vertices, pass["crossings"] = p.crossings;
    pass["seconds"] = p.seconds;
    passes.append(pass);
  }
  d["passes"] = passes, d["degenerate_tests"] = r.degenerate_tests;
  d["cleanup"] = to_dict(r.cleanup), d["simplify"] = to_dict(r.simplify);
  d["angle_weight"] = r.angle_weight, d["vertices"] = r.vertices, d["faces"] = r.faces;
  d["grid_reached_tolerance"] = r.grid_reached_tolerance, d["grid_fold_rounds"] = r.grid_fold_rounds;
  d["grid_worst_error"] = r.grid_worst_error, d["frame_warnings"] = r.frame_warnings;
  d["landmark_warnings"] = r.landmark_warnings, d["landmark_outputs"] = r.landmark_outputs;
  d["size_warning"] = r.size_warning;
  py::list inputs;
  for (const CompatInputReport& in : r.inputs) inputs.append(to_dict(in));
  d["inputs"] = inputs, d["stage_seconds"] = stage_seconds(r.stage_seconds);
  return d;
}

}  // namespace mm::python
