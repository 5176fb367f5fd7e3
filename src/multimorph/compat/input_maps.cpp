// Stage 1 of make_compatible: the inputs' maps, brought into correspondence (detail/methods.h).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <numbers>

#include "multimorph/compat/align.h"
#include "multimorph/compat/detail/methods.h"
#include "multimorph/core/stopwatch.h"

namespace mm::detail {

InputMaps input_maps(const std::vector<TriMesh>& meshes, const std::vector<std::vector<int>>& landmarks,
                     const CompatOptions& options, double angle_weight, CompatReport& report) {
  Stopwatch total;
  const size_t n = meshes.size();
  InputMaps out;
  std::vector<std::vector<Vec3>>& maps = out.maps;
  maps.resize(n);
  SphereMapOptions map_options = options.sphere_map;
  map_options.angle_weight = angle_weight;
  // The inputs are independent here, so they run in parallel (TBB shares the cores with the maps'
  // own parallel loops).
  SerializedProgress progress(options.progress);
  tbb::parallel_for(size_t{0}, n, [&](size_t i) {
    CompatInputReport& r = report.inputs[i];
    Stopwatch watch;
    SphereMapOptions o = map_options;
    o.progress = progress.prefixed("sphere map " + r.name + ": ");
    SphereMap map = sphere_map(meshes[i], o);
    r.sphere_map = map.report;
    r.stage_seconds.push_back({"sphere map", watch.lap()});
    maps[i] = options.align == AlignMode::None
                  ? std::move(map.directions)
                  : align_to_shape(meshes[i], map.directions,
                                   options.align == AlignMode::Principal ? AlignFrame::Principal : AlignFrame::World);
    r.stage_seconds.push_back({"align", watch.lap()});
  });
  if (options.align == AlignMode::Auto && n > 1) {
    Stopwatch watch;
    std::vector<SphereMapReport> reports;
    for (const CompatInputReport& r : report.inputs) reports.push_back(r.sphere_map);
    RegistrationOptions registration = options.registration;
    registration.sphere_map = map_options;
    registration.landmarks = landmarks;
    Registration reg = register_maps(meshes, maps, reports, registration, progress.prefixed(""));
    out.placed = std::move(reg.placed);
    for (size_t i = 0; i < n; ++i) {
      if (reg.inputs[i].reference) out.reference = static_cast<int>(i);
      report.inputs[i].registration = reg.inputs[i];
      report.inputs[i].sphere_map = reports[i];
      report.inputs[i].stage_seconds.push_back({"registration", reg.inputs[i].seconds});
    }
    report.stage_seconds.push_back({"registration", watch.lap()});
  }
  if (!landmarks.empty()) {
    // The landmarks' targets: their directions in the map every other is registered to (the first
    // input's when no registration ran), bit for bit, so that they coincide in every map.
    const size_t reference = std::max(out.reference, 0);
    std::vector<Vec3>& targets = out.landmark_directions;
    targets.clear();
    for (int v : landmarks[reference]) targets.push_back(maps[reference][v]);
    tbb::parallel_for(size_t{0}, n, [&](size_t i) {
      if (i == reference) return;
      Stopwatch watch;
      const LandmarkStart start = report.inputs[i].registration.alike ? LandmarkStart::AsIs : LandmarkStart::Align;
      LandmarkFit fit = fit_landmarks(meshes[i], maps[i], landmarks[i], targets, start, map_options,
                                      progress.prefixed(report.inputs[i].name + ": "));
      maps[i] = std::move(fit.directions);
      report.inputs[i].landmark_error_deg = fit.max_error * 180.0 / std::numbers::pi;
      report.inputs[i].landmark_distortion = fit.max_distortion;
      report.inputs[i].stage_seconds.push_back({"landmarks", watch.lap()});
    });
  }
  report.stage_seconds.push_back({"sphere maps", total.lap()});
  return out;
}

}  // namespace mm::detail
