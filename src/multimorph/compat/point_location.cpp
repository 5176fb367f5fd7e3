#include "multimorph/compat/point_location.h"

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

#include "multimorph/core/errors.h"
#include "multimorph/core/sphere_predicates.h"
#include "multimorph/core/topology.h"

namespace mm {

struct SphereLocator::Impl {
  const std::vector<Tri>* triangles;
  const std::vector<Vec3>* directions;
  std::vector<int> twin;  // half-edge 3f+k (corner k -> k+1) to the neighbouring half-edge
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  // Orientation of d against the three edges: side[k] >= 0 means d is left of (or on) the arc
  // opposite corner k.
  std::array<int, 3> sides(int f, const Vec3& d) const {
    const Tri& t = (*triangles)[f];
    const Vec3 &a = (*directions)[t[0]], &b = (*directions)[t[1]], &c = (*directions)[t[2]];
    return {orientation_on_sphere(d, b, c), orientation_on_sphere(d, c, a), orientation_on_sphere(d, a, b)};
  }

  SphereLocation finish(int f, const Vec3& d) const {
    const Tri& t = (*triangles)[f];
    return {f, chord_barycentric((*directions)[t[0]], (*directions)[t[1]], (*directions)[t[2]], d)};
  }

  // Visibility walk from face f; alternates the edge tried first so it cannot cycle.
  int walk(int f, const Vec3& d, int max_steps) const {
    for (int step = 0; step < max_steps; ++step) {
      const auto s = sides(f, d);
      if (s[0] >= 0 && s[1] >= 0 && s[2] >= 0) return f;
      int k = -1;
      for (int i = 0; i < 3; ++i) {
        const int j = (i + step) % 3;
        if (s[j] < 0) {
          k = j;
          break;
        }
      }
      const int h = twin[3 * f + (k + 1) % 3];  // edge opposite corner k runs from corner k+1 to k+2
      if (h < 0) return -1;
      f = h / 3;
    }
    return -1;
  }

  int brute_force(const Vec3& d) const {
    for (int f = 0; f < static_cast<int>(triangles->size()); ++f) {
      const auto s = sides(f, d);
      if (s[0] >= 0 && s[1] >= 0 && s[2] >= 0) return f;
    }
    return -1;
  }

  int embree_guess(const Vec3& d) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh{};
    const Vec3 u = d.normalized();
    rh.ray.org_x = rh.ray.org_y = rh.ray.org_z = 0.0f;
    rh.ray.dir_x = static_cast<float>(u.x());
    rh.ray.dir_y = static_cast<float>(u.y());
    rh.ray.dir_z = static_cast<float>(u.z());
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = 0xffffffffu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &context, &rh);
    return rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? 0 : static_cast<int>(rh.hit.primID);
  }
};

Vec3 chord_barycentric(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 w(std::max(0.0, d.dot(b.cross(c))), std::max(0.0, d.dot(c.cross(a))), std::max(0.0, d.dot(a.cross(b))));
  const double sum = w.sum();
  if (sum > 0.0 && std::isfinite(sum)) return w / sum;
  return Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3);  // a degenerate sliver: any point of it will do
}

SphereLocator::SphereLocator(const std::vector<Tri>& triangles, const std::vector<Vec3>& directions)
    : impl_(std::make_unique<Impl>()) {
  impl_->triangles = &triangles;
  impl_->directions = &directions;
  if (triangles.empty()) throw InvalidInput("point location needs a non-empty triangulation");
  impl_->twin = build_topology(TriMesh{directions, triangles}).twin;

  // No "threads=N": with TBB tasking Embree makes that a process-wide TBB limit.
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw SolverError("Embree device could not be created");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), directions.size()));
  for (size_t i = 0; i < directions.size(); ++i)
    for (int c = 0; c < 3; ++c) v[3 * i + c] = static_cast<float>(directions[i][c]);
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), triangles.size()));
  for (size_t f = 0; f < triangles.size(); ++f)
    for (int c = 0; c < 3; ++c) idx[3 * f + c] = static_cast<unsigned>(triangles[f][c]);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
}

SphereLocator::~SphereLocator() = default;
SphereLocator::SphereLocator(SphereLocator&&) noexcept = default;
SphereLocator& SphereLocator::operator=(SphereLocator&&) noexcept = default;

SphereLocation SphereLocator::locate(const Vec3& d) const {
  const int guess = impl_->embree_guess(d);
  const int steps = 64 + static_cast<int>(4 * std::sqrt(static_cast<double>(impl_->triangles->size())));
  int f = impl_->walk(guess, d, steps);
  if (f < 0) f = impl_->brute_force(d);
  if (f < 0) throw SolverError("point location failed: the sphere map is not bijective");
  return impl_->finish(f, d);
}

std::vector<SphereLocation> SphereLocator::locate(const std::vector<Vec3>& ds) const {
  std::vector<SphereLocation> out(ds.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, ds.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) out[i] = locate(ds[i]);
  });
  return out;
}

}  // namespace mm
