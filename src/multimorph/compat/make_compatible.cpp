// make_compatible: the policy of the compat stage (checked options, oriented and named inputs,
// landmark points made vertices, the output frame), around its stages (detail/methods.h).
#include "multimorph/compat/make_compatible.h"

#include <cmath>
#include <cstdio>

#include "multimorph/compat/detail/methods.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/validate.h"
#include "multimorph/measure/distance.h"

namespace mm {
namespace {

void check_grid(const GridSpec& g) {
  const bool ok = g.kind == GridSpec::Kind::UV    ? g.meridians >= 3 && g.parallels >= 1
                  : g.kind == GridSpec::Kind::Ico ? g.level >= 0 && g.level <= 10
                  : g.kind == GridSpec::Kind::Octa
                      ? g.size >= 2 && g.size % 2 == 0
                      : g.epsilon > 0 && std::isfinite(g.epsilon) && g.max_vertices >= 12 && g.start_level >= 0 &&
                            g.start_level <= 8;
  if (!ok) throw InvalidInput("grid '" + g.name + "': its sizes are out of range (parse_grid_spec makes valid grids)");
}

void check_options(const CompatOptions& o) {
  if (const auto* a = std::get_if<RemeshOptions>(&o.method)) {
    check_grid(a->grid);
    if (!(a->crease_angle_deg >= 0 && a->crease_angle_deg < 180))
      throw InvalidInput("the crease angle must be in [0, 180) degrees, not " + std::to_string(a->crease_angle_deg));
  } else {
    const auto& b = std::get<OverlayOptions>(o.method);
    if (b.simplify.target_vertices < 0 || !(b.simplify.max_error >= 0))
      throw InvalidInput("simplify: the vertex target and the error bound must not be negative");
    if (!(b.max_vertices >= 3)) throw InvalidInput("the supermesh's vertex limit must be at least 3");
  }
  if (o.sphere_map.angle_weight && (!(*o.sphere_map.angle_weight > 0) || !std::isfinite(*o.sphere_map.angle_weight)))
    throw InvalidInput("the maps' angle weight must be a positive number, not " +
                       std::to_string(*o.sphere_map.angle_weight));
  if (o.sphere_map.progress) throw InvalidInput("make_compatible reports progress through CompatOptions::progress");
  if (!o.sphere_map.targets.empty()) throw InvalidInput("make_compatible sets the maps' targets itself (registration)");
}

// The vertex a landmark names: an index, or the closest surface point to a point, made a vertex
// when it is not one already (the face there split in three, or the edge there and its two faces
// split in two). Returns the index; `added` counts new vertices.
int landmark_vertex(TriMesh& mesh, const Landmark& l, const std::string& name, int& added) {
  if (const int* v = std::get_if<int>(&l)) {
    if (*v < 0 || *v >= mesh.num_vertices())
      throw InvalidInput("landmarks: " + name + " has no vertex " + std::to_string(*v) + " (it has " +
                         std::to_string(mesh.num_vertices()) + ")");
    return *v;
  }
  const Vec3 p = std::get<Vec3>(l);
  if (!p.allFinite()) throw InvalidInput("landmarks: a point of " + name + " is not finite");
  const ClosestPointQuery query(mesh);
  const auto hit = query.closest(p);
  const Tri t = mesh.triangles[hit.face];
  const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
  const Vec3 n = (b - a).cross(c - a);
  const Vec3 bary = Vec3(n.dot((c - b).cross(hit.point - b)), n.dot((a - c).cross(hit.point - c)),
                         n.dot((b - a).cross(hit.point - a))) /
                    n.squaredNorm();
  const double tiny = 1e-9;
  for (int k = 0; k < 3; ++k)
    if (bary[k] > 1 - tiny) return t[k];  // at a corner
  const int v = mesh.num_vertices();
  mesh.positions.push_back(hit.point);
  ++added;
  for (int k = 0; k < 3; ++k)
    if (bary[k] < tiny) {  // on the edge opposite corner k: split it and the face across it
      const int e0 = t[(k + 1) % 3], e1 = t[(k + 2) % 3];
      const size_t faces = mesh.triangles.size();
      for (size_t f = 0; f < faces; ++f)
        for (int s = 0; s < 3; ++s)
          if (mesh.triangles[f][s] == e1 && mesh.triangles[f][(s + 1) % 3] == e0) {  // the face across the edge
            const int o = mesh.triangles[f][(s + 2) % 3];
            mesh.triangles[f] = {e1, v, o};
            mesh.triangles.push_back({v, e0, o});
            break;
          }
      mesh.triangles[hit.face] = {t[k], e0, v};
      mesh.triangles.push_back({t[k], v, e1});
      return v;
    }
  mesh.triangles[hit.face] = {t[0], t[1], v};
  mesh.triangles.push_back({t[1], t[2], v});
  mesh.triangles.push_back({t[2], t[0], v});
  return v;
}

// Every input's landmarks as vertex indices; points become vertices of the inputs.
std::vector<std::vector<int>> landmark_vertices(std::vector<TriMesh>& meshes, const std::vector<std::string>& names,
                                                const std::vector<std::vector<Landmark>>& landmarks,
                                                CompatReport& report) {
  if (landmarks.empty()) return {};
  if (landmarks.size() != meshes.size())
    throw InvalidInput("landmarks: " + std::to_string(landmarks.size()) + " lists for " +
                       std::to_string(meshes.size()) + " inputs; one list per input is needed");
  std::vector<std::vector<int>> out(meshes.size());
  for (size_t i = 0; i < meshes.size(); ++i) {
    if (landmarks[i].size() != landmarks[0].size() || landmarks[i].empty())
      throw InvalidInput("landmarks: " + names[i] + " has " + std::to_string(landmarks[i].size()) + " landmarks, " +
                         names[0] + " has " + std::to_string(landmarks[0].size()));
    for (const Landmark& l : landmarks[i])
      out[i].push_back(landmark_vertex(meshes[i], l, names[i], report.inputs[i].landmark_vertices));
    for (size_t a = 0; a < out[i].size(); ++a)
      for (size_t b = a + 1; b < out[i].size(); ++b)
        if (out[i][a] == out[i][b])
          throw InvalidInput("landmarks: " + names[i] + " has landmarks " + std::to_string(a + 1) + " and " +
                             std::to_string(b + 1) + " at one point (vertex " + std::to_string(out[i][a]) + ")");
  }
  return out;
}

// Each output's landmark error (its landmark vertices against the landmarks on its input), and the
// warnings for extreme or inexact warps.
void check_landmarks(const CompatibleSet& set, const std::vector<TriMesh>& meshes,
                     const std::vector<std::vector<int>>& landmarks, CompatReport& report) {
  for (size_t i = 0; i < landmarks.size(); ++i) {
    CompatInputReport& r = report.inputs[i];
    const double diagonal = bounding_box(meshes[i]).diagonal();
    for (size_t k = 0; k < landmarks[i].size(); ++k) {
      const double d = (set.shapes[i][report.landmark_outputs[k]] - meshes[i].positions[landmarks[i][k]]).norm();
      r.landmark_error = std::max(r.landmark_error, diagonal > 0 ? d / diagonal : d);
    }
    char text[256];
    if (r.landmark_distortion > kLandmarkDistortionWarning) {
      std::snprintf(text, sizeof text,
                    "%s: meeting its landmarks distorts its map up to %.0fx (a triangle's shape); are they the "
                    "points that correspond?",
                    r.name.c_str(), r.landmark_distortion);
      report.landmark_warnings.push_back(text);
    }
    if (r.landmark_error > 1e-9) {
      std::snprintf(text, sizeof text, "%s: a landmark is %.3g %% of its diagonal from its output vertex",
                    r.name.c_str(), 100 * r.landmark_error);
      report.landmark_warnings.push_back(text);
    }
  }
}

// The size warning (CompatReport::size_warning) for inputs whose diagonals differ much.
std::string size_warning(const std::vector<TriMesh>& meshes, const std::vector<std::string>& names) {
  size_t small = 0, large = 0;
  std::vector<double> diagonal;
  for (size_t i = 0; i < meshes.size(); ++i) {
    diagonal.push_back(bounding_box(meshes[i]).diagonal());
    if (diagonal[i] < diagonal[small]) small = i;
    if (diagonal[i] > diagonal[large]) large = i;
  }
  if (!(diagonal[large] > kSizeRatioWarning * diagonal[small])) return {};
  char text[512];
  std::snprintf(text, sizeof text, "the inputs' sizes differ %.3gx: %s (diagonal %.3g) to %s (%.3g)",
                diagonal[large] / diagonal[small], names[small].c_str(), diagonal[small], names[large].c_str(),
                diagonal[large]);
  return text;
}

void normalize_in_place(std::vector<Vec3>& positions) {
  const BoundingBox box = bounding_box(TriMesh{positions, {}});
  const double scale = box.diagonal() > 0 ? 1.0 / box.diagonal() : 1.0;
  for (Vec3& p : positions) p = (p - box.center()) * scale;
}

// Each output's similarity onto the first through the correspondence (uniform vertex weights),
// warnings where it is large, applied as `frame` says.
void fit_frames(CompatibleSet& set, OutputFrame frame, CompatReport& report) {
  const std::vector<double> weights(set.num_vertices(), 1.0);
  for (int k = 1; k < set.num_objects(); ++k) {
    CompatInputReport& r = report.inputs[k];
    r.to_first = fit_similarity(set.shapes[k], set.shapes[0], weights, frame != OutputFrame::Rigid);
    const Similarity scaled =
        frame == OutputFrame::Rigid ? fit_similarity(set.shapes[k], set.shapes[0], weights) : r.to_first;
    const double ratio = std::max(scaled.scale, 1.0 / scaled.scale);
    if (frame == OutputFrame::Own && (r.to_first.angle_deg() > 45 || ratio > 3)) {
      char text[256];
      std::snprintf(text, sizeof text, "%s: its correspondence turns it %.0f° and scales it %.2fx onto %s",
                    r.name.c_str(), r.to_first.angle_deg(), scaled.scale, report.inputs[0].name.c_str());
      report.frame_warnings.push_back(text);
    }
    if (frame != OutputFrame::Own)
      for (Vec3& p : set.shapes[k]) p = r.to_first(p);
  }
}

}  // namespace

AlignMode parse_align_mode(std::string_view name) {
  if (name == "auto") return AlignMode::Auto;
  if (name == "world") return AlignMode::World;
  if (name == "principal") return AlignMode::Principal;
  if (name == "none") return AlignMode::None;
  throw InvalidInput("align " + std::string(name) + ": expected auto, world, principal or none");
}

double default_angle_weight(const CompatMethod& method) {
  const auto* remesh = std::get_if<RemeshOptions>(&method);
  return !remesh || remesh->grid.kind == GridSpec::Kind::Adaptive ? 10.0 : kDefaultAngleWeight;
}

CompatResult make_compatible(const std::vector<TriMesh>& inputs, const std::vector<std::string>& given_names,
                             const CompatOptions& options) {
  check_options(options);
  if (inputs.empty()) throw InvalidInput("make_compatible: no meshes");
  if (given_names.size() != inputs.size())
    throw InvalidInput("make_compatible: " + std::to_string(given_names.size()) + " names for " +
                       std::to_string(inputs.size()) + " meshes");
  CompatResult result;
  CompatReport& report = result.report;
  const std::vector<std::string> names = unique_names(given_names);
  const size_t n = inputs.size();
  report.inputs.resize(n);
  std::vector<TriMesh> meshes = inputs;
  for (size_t i = 0; i < n; ++i) {
    CompatInputReport& r = report.inputs[i];
    r.name = names[i];
    r.reoriented = prepare_morph_input(meshes[i], names[i]);
  }
  const std::vector<std::vector<int>> landmarks = landmark_vertices(meshes, names, options.landmarks, report);
  if (!options.normalize && options.frame != OutputFrame::Similarity) report.size_warning = size_warning(meshes, names);
  for (size_t i = 0; i < n; ++i) {
    report.inputs[i].input_vertices = meshes[i].num_vertices();
    report.inputs[i].input_faces = meshes[i].num_faces();
  }
  if (const auto* overlay = std::get_if<OverlayOptions>(&options.method)) {  // before minutes of maps
    std::vector<int> sizes;
    for (const TriMesh& m : meshes) sizes.push_back(m.num_vertices());
    require_supermesh_within(sizes, overlay->max_vertices);
  }
  report.angle_weight = options.sphere_map.angle_weight.value_or(default_angle_weight(options.method));

  const detail::InputMaps maps = detail::input_maps(meshes, landmarks, options, report.angle_weight, report);
  if (const auto* remesh = std::get_if<RemeshOptions>(&options.method))
    result.set = detail::remesh_method(meshes, maps, *remesh, options, report);
  else
    result.set = detail::overlay_method(meshes, maps, std::get<OverlayOptions>(options.method), options, report);
  result.set.names = names;
  check_landmarks(result.set, meshes, landmarks, report);
  fit_frames(result.set, options.frame, report);
  if (options.normalize)
    for (std::vector<Vec3>& shape : result.set.shapes) normalize_in_place(shape);
  return result;
}

}  // namespace mm
