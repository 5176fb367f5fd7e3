#include "json_reports.h"

namespace mm::cli {

nlohmann::json stage_seconds_json(const std::vector<std::pair<std::string, double>>& stages) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [stage, seconds] : stages) j[stage] = seconds;
  return j;
}

nlohmann::json sphere_map_report_json(const SphereMapReport& r) {
  return {{"method", r.method},
          {"fallback_reason", r.fallback_reason},
          {"flips_before_repair", r.flips_before_repair},
          {"mean_log_area_ratio", r.mean_log_area_ratio},
          {"min_area_ratio", r.min_area_ratio},
          {"max_area_ratio", r.max_area_ratio},
          {"mean_quasi_conformal", r.mean_qc},
          {"max_quasi_conformal", r.max_qc},
          {"min_spherical_area", r.min_spherical_area},
          {"sweeps", r.sweeps},
          {"energy", r.energy},
          {"seconds", stage_seconds_json(r.stage_seconds)}};
}

nlohmann::json similarity_json(const Similarity& s) {
  nlohmann::json rotation = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) rotation.push_back({s.rotation(i, 0), s.rotation(i, 1), s.rotation(i, 2)});
  return {{"rotation", rotation},
          {"angle_deg", s.angle_deg()},
          {"scale", s.scale},
          {"translation", {s.translation.x(), s.translation.y(), s.translation.z()}}};
}

nlohmann::json registration_json(const InputRegistration& g) {
  return {{"reference", g.reference},
          {"orientation_deg", g.orientation_deg},
          {"orientation_residual_percent", 100 * g.orientation_score},
          {"runner_up_residual_percent", 100 * g.runner_up_score},
          {"to_reference", similarity_json(g.to_reference)},
          {"alike", g.alike},
          {"warped", g.registered},
          {"map_untangled", g.untangled},
          {"kept_because", g.kept_because},
          {"targets_folded_percent", 100 * g.targets_folded},
          {"distortion_ratio", g.distortion_ratio},
          {"residual_before_percent", 100 * g.residual_before},
          {"residual_percent", 100 * g.residual},
          {"seconds", g.seconds}};
}

nlohmann::json compat_report_json(const CompatReport& r) {
  nlohmann::json inputs = nlohmann::json::array();
  for (const CompatInputReport& in : r.inputs)
    inputs.push_back({{"name", in.name},
                      {"input_vertices", in.input_vertices},
                      {"input_faces", in.input_faces},
                      {"reoriented", in.reoriented},
                      {"landmark_vertices_added", in.landmark_vertices},
                      {"registration", registration_json(in.registration)},
                      {"to_first", similarity_json(in.to_first)},
                      {"sphere_map", sphere_map_report_json(in.sphere_map)},
                      {"landmark_error_deg", in.landmark_error_deg},
                      {"landmark_error_percent", 100 * in.landmark_error},
                      {"landmark_distortion", in.landmark_distortion},
                      {"hausdorff_percent", 100 * in.hausdorff},
                      {"rms_percent", 100 * in.rms},
                      {"max_normal_deviation_deg", in.max_normal_deviation_deg},
                      {"mean_normal_deviation_deg", in.mean_normal_deviation_deg},
                      {"folded_faces", in.folded_faces},
                      {"folded_area_percent", 100 * in.folded_area_fraction},
                      {"fold_repair", {{"folded_before", in.folded_before_repair}, {"moves", in.repair_moves}}},
                      {"follow_reference", {{"matched", in.follow.matched}, {"reached", in.follow.reached}}},
                      {"meet_stuck", {{"matched", in.meet.matched}, {"reached", in.meet.reached}}},
                      {"creases",
                       {{"sharp_edges", in.creases.sharp_edges},
                        {"creases", in.creases.creases},
                        {"undone", in.creases.rejected_creases},
                        {"vertices", in.creases.snapped}}},
                      {"seconds", stage_seconds_json(in.stage_seconds)}});
  nlohmann::json passes = nlohmann::json::array();
  for (const OverlayPass& p : r.passes)
    passes.push_back(
        {{"merges", p.merges}, {"supermesh_vertices", p.vertices}, {"crossings", p.crossings}, {"seconds", p.seconds}});
  return {{"method", r.method},
          {"grid", r.grid},
          {"schedule", r.schedule},
          {"passes", passes},
          {"degenerate_tests", r.degenerate_tests},
          {"cleanup", {{"vertices_before", r.cleanup.vertices_before}, {"vertices_after", r.cleanup.vertices_after}}},
          {"simplify",
           {{"vertices_before", r.simplify.vertices_before},
            {"vertices_after", r.simplify.vertices_after},
            {"worst_quadric_error", r.simplify.worst_error}}},
          {"vertices", r.vertices},
          {"faces", r.faces},
          {"angle_weight", r.angle_weight},
          {"grid_reached_tolerance", r.grid_reached_tolerance},
          {"grid_fold_rounds", r.grid_fold_rounds},
          {"grid_worst_error_percent", 100 * r.grid_worst_error},
          {"frame_warnings", r.frame_warnings},
          {"landmark_warnings", r.landmark_warnings},
          {"size_warning", r.size_warning},
          {"landmark_outputs", r.landmark_outputs},
          {"inputs", inputs},
          {"seconds", stage_seconds_json(r.stage_seconds)}};
}

}  // namespace mm::cli
