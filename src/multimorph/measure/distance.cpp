#include "multimorph/measure/distance.h"

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <cmath>
#include <random>

#include "multimorph/core/errors.h"

namespace mm {

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi regions of the vertices, then the edges, then the interior.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = va + vb + vc;
  if (!(denom > 0)) {  // degenerate triangle: the best of its three edges
    Vec3 best = a;
    for (auto [u, v] : {std::pair{a, b}, {b, c}, {c, a}}) {
      const Vec3 e = v - u;
      const double len2 = e.squaredNorm();
      const double t = len2 > 0 ? std::clamp((p - u).dot(e) / len2, 0.0, 1.0) : 0.0;
      const Vec3 q = u + t * e;
      if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
    }
    return best;
  }
  return a + ab * (vb / denom) + ac * (vc / denom);
}

struct ClosestPointQuery::Impl {
  const TriMesh* mesh;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

struct QueryState {
  const TriMesh* mesh;
  Vec3 p;
  ClosestPointQuery::Result best;
};

bool closest_callback(RTCPointQueryFunctionArguments* args) {
  auto* state = static_cast<QueryState*>(args->userPtr);
  const Tri& t = state->mesh->triangles[args->primID];
  const auto& P = state->mesh->positions;
  const Vec3 q = closest_point_on_triangle(state->p, P[t[0]], P[t[1]], P[t[2]]);
  const double d = (q - state->p).norm();
  if (d < state->best.distance) {
    state->best = {d, static_cast<int>(args->primID), q};
    // Shrink the search sphere (float, rounded up so the true closest stays inside).
    args->query->radius =
        std::nextafter(static_cast<float>(d), std::numeric_limits<float>::infinity()) * 1.0001f + 1e-30f;
    return true;
  }
  return false;
}

}  // namespace

ClosestPointQuery::ClosestPointQuery(const TriMesh& mesh) : impl_(std::make_unique<Impl>()) {
  if (mesh.triangles.empty()) throw InvalidInput("closest-point queries need a mesh with faces");
  impl_->mesh = &mesh;
  // No "threads=N": with TBB tasking Embree makes that a process-wide TBB limit.
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw SolverError("Embree device could not be created");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.positions.size()));
  for (size_t i = 0; i < mesh.positions.size(); ++i)
    for (int c = 0; c < 3; ++c) v[3 * i + c] = static_cast<float>(mesh.positions[i][c]);
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), mesh.triangles.size()));
  for (size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int c = 0; c < 3; ++c) idx[3 * f + c] = static_cast<unsigned>(mesh.triangles[f][c]);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
}

ClosestPointQuery::~ClosestPointQuery() = default;
ClosestPointQuery::ClosestPointQuery(ClosestPointQuery&&) noexcept = default;
ClosestPointQuery& ClosestPointQuery::operator=(ClosestPointQuery&&) noexcept = default;

ClosestPointQuery::Result ClosestPointQuery::closest(const Vec3& p) const {
  return closest(p, std::numeric_limits<double>::infinity());
}

ClosestPointQuery::Result ClosestPointQuery::closest(const Vec3& p, double bound) const {
  QueryState state{impl_->mesh, p, {std::numeric_limits<double>::infinity(), -1, p}};
  RTCPointQuery query;
  query.x = static_cast<float>(p.x());
  query.y = static_cast<float>(p.y());
  query.z = static_cast<float>(p.z());
  query.time = 0.0f;
  // The search sphere is in float around the rounded point: widened by the rounding.
  const double rounding = 1e-6 * p.cwiseAbs().maxCoeff() + 1e-30;
  query.radius =
      std::isfinite(bound) ? static_cast<float>((bound + rounding) * 1.0001) : std::numeric_limits<float>::infinity();
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(impl_->scene, &query, &context, closest_callback, &state);
  if (state.best.face < 0 && std::isfinite(bound)) return closest(p);  // the bound was wrong: search everywhere
  return state.best;
}

namespace {

struct Samples {
  std::vector<Vec3> boundary;  // vertices and edge points: count for the maximum only
  std::vector<Vec3> interior;  // area-uniform face samples: the maximum, mean and RMS
};

Samples sample_surface(const TriMesh& m, int face_samples) {
  Samples s;
  s.boundary = m.positions;
  // Edge points: each face's three edges, spaced at the mean face-sample spacing.
  const double area = surface_area(m);
  const double spacing = std::sqrt(area / std::max(1, face_samples));
  for (const Tri& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const Vec3& a = m.positions[t[k]];
      const Vec3& b = m.positions[t[(k + 1) % 3]];
      if (t[k] > t[(k + 1) % 3]) continue;  // each interior edge once (its other face has it reversed)
      const int n = std::min(64, static_cast<int>((b - a).norm() / spacing));
      for (int i = 1; i <= n; ++i) s.boundary.push_back(a + (b - a) * (i / (n + 1.0)));
    }
  // Face points: area-proportional choice of face, uniform inside it; fixed seed.
  std::vector<double> cdf(m.triangles.size());
  double acc = 0.0;
  for (size_t f = 0; f < m.triangles.size(); ++f) {
    const Tri& t = m.triangles[f];
    acc += (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]).norm();
    cdf[f] = acc;
  }
  std::mt19937_64 rng(0x5eed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  s.interior.reserve(face_samples);
  for (int i = 0; i < face_samples && acc > 0; ++i) {
    const size_t f = std::min(
        cdf.size() - 1, static_cast<size_t>(std::lower_bound(cdf.begin(), cdf.end(), u01(rng) * acc) - cdf.begin()));
    double r1 = u01(rng), r2 = u01(rng);
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
    const Tri& t = m.triangles[f];
    s.interior.push_back(m.positions[t[0]] + r1 * (m.positions[t[1]] - m.positions[t[0]]) +
                         r2 * (m.positions[t[2]] - m.positions[t[0]]));
  }
  return s;
}

OneSidedDistance one_sided(const Samples& from, const ClosestPointQuery& to) {
  struct Acc {
    double max = 0, sum = 0, sum2 = 0;
  };
  auto run = [&](const std::vector<Vec3>& pts) {
    return tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, pts.size(), 2048), Acc{},
        [&](const tbb::blocked_range<size_t>& r, Acc a) {
          for (size_t i = r.begin(); i != r.end(); ++i) {
            const double d = to.closest(pts[i]).distance;
            a.max = std::max(a.max, d);
            a.sum += d;
            a.sum2 += d * d;
          }
          return a;
        },
        [](Acc x, const Acc& y) {
          x.max = std::max(x.max, y.max);
          x.sum += y.sum;
          x.sum2 += y.sum2;
          return x;
        });
  };
  const Acc b = run(from.boundary);
  const Acc i = run(from.interior);
  OneSidedDistance d;
  d.samples = static_cast<int>(from.boundary.size() + from.interior.size());
  d.max = std::max(b.max, i.max);
  const double n = std::max<size_t>(1, from.interior.size());
  d.mean = i.sum / n;
  d.rms = std::sqrt(i.sum2 / n);
  return d;
}

void require_measurable(const TriMesh& m, const char* which) {
  if (m.triangles.empty()) throw InvalidInput(std::string("surface distance: mesh ") + which + " has no faces");
  for (const Vec3& p : m.positions)
    if (!p.allFinite())
      throw InvalidInput(std::string("surface distance: mesh ") + which + " has non-finite coordinates");
}

}  // namespace

SurfaceDistance surface_distance(const TriMesh& a, const TriMesh& b, const DistanceOptions& options) {
  require_measurable(a, "A");
  require_measurable(b, "B");
  auto count = [&](const TriMesh& m) {
    return options.face_samples > 0 ? options.face_samples : std::max(100000, 10 * m.num_faces());
  };
  const ClosestPointQuery qa(a), qb(b);
  SurfaceDistance d;
  d.a_to_b = one_sided(sample_surface(a, count(a)), qb);
  d.b_to_a = one_sided(sample_surface(b, count(b)), qa);
  return d;
}

}  // namespace mm
