#include "multimorph/render/render.h"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "multimorph/core/errors.h"
#include "multimorph/core/normals.h"
#include "multimorph/core/stopwatch.h"

namespace mm {

Eigen::Vector2d Camera::project(const Vec3& p) const {
  const Vec3 q = p - eye;
  const double z = q.dot(forward);
  return {0.5 * width + focal_px * q.dot(right) / z, 0.5 * height - focal_px * q.dot(up) / z};
}

BoundingBox union_box(const BoundingBox& a, const BoundingBox& b) {
  return {a.min.cwiseMin(b.min), a.max.cwiseMax(b.max)};
}

Camera fit_camera(const BoundingBox& box, const RenderOptions& o) {
  if (o.width < 1 || o.height < 1 || o.width > 32768 || o.height > 32768)
    throw InvalidInput("image size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                       " is not in 1..32768 per side");
  if (!(o.elevation_deg > -90.0 && o.elevation_deg < 90.0)) throw InvalidInput("elevation must be in (-90, 90) degrees");
  if (!std::isfinite(o.azimuth_deg)) throw InvalidInput("azimuth must be finite");
  if (!(o.fov_deg > 0.0 && o.fov_deg < 170.0)) throw InvalidInput("field of view must be in (0, 170) degrees");
  if (!(o.margin >= 0.0 && std::isfinite(o.margin))) throw InvalidInput("margin must be finite and >= 0");
  constexpr double deg = std::numbers::pi / 180.0;
  const double az = o.azimuth_deg * deg, el = o.elevation_deg * deg;
  const Vec3 towards_eye(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
  Camera c;
  c.width = o.width;
  c.height = o.height;
  c.forward = -towards_eye;
  c.right = c.forward.cross(Vec3::UnitY()).normalized();
  c.up = c.right.cross(c.forward);
  c.focal_px = 0.5 * o.height / std::tan(0.5 * o.fov_deg * deg);
  const double half_angle = std::atan(0.5 * std::min(o.width, o.height) / c.focal_px);
  double radius = 0.5 * box.diagonal();
  if (!(radius > 0.0) || !std::isfinite(radius)) radius = 1.0;
  c.eye = box.center() + towards_eye * (radius * (1.0 + o.margin) / std::sin(half_angle));
  return c;
}

// ---------------------------------------------------------------------------------------------

namespace {

struct Layer {
  std::vector<float> vertices;    // 3V (+1 padding float that Embree's SSE loads may touch)
  std::vector<unsigned> indices;  // 3F
  std::vector<float> normals;     // 3G: corner-normal groups (core/normals.h)
  std::vector<int> corner_group;  // 3F: group of corner 3f+k
};

Layer make_layer(const TriMesh& mesh, double crease_deg, const char* what) {
  if (mesh.empty()) throw TopologyError(std::string(what) + " has no triangles");
  const int nv = mesh.num_vertices();
  const size_t nf = mesh.triangles.size();
  Layer l;
  l.vertices.resize(3 * static_cast<size_t>(nv) + 1, 0.0f);
  l.indices.resize(3 * nf);
  std::atomic<bool> finite = true, in_range = true;
  tbb::parallel_for(tbb::blocked_range<int>(0, nv, 8192), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i) {
      const Vec3& p = mesh.positions[i];
      if (!p.allFinite()) finite = false;
      for (int c = 0; c < 3; ++c) l.vertices[3 * i + c] = static_cast<float>(p[c]);
    }
  });
  tbb::parallel_for(tbb::blocked_range<size_t>(0, nf, 8192), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t f = r.begin(); f != r.end(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.triangles[f][k];
        if (v < 0 || v >= nv) in_range = false;
        l.indices[3 * f + k] = static_cast<unsigned>(v);
      }
  });
  if (!finite) throw TopologyError(std::string(what) + " has a vertex that is not finite");
  if (!in_range) throw TopologyError(std::string(what) + " has a triangle index out of range");
  CornerNormalGroups groups = corner_normal_groups(mesh, crease_deg);
  l.corner_group = std::move(groups.corner_group);
  l.normals.resize(3 * groups.normals.size());
  for (size_t i = 0; i < groups.normals.size(); ++i)
    for (int c = 0; c < 3; ++c) l.normals[3 * i + c] = static_cast<float>(groups.normals[i][c]);
  return l;
}

}  // namespace

struct MeshRenderer::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<Layer> layers;  // index = Embree geometry id: 0 the mesh, 1 the overlay
  BoundingBox box;
  std::vector<std::pair<std::string, double>> stage_seconds;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

MeshRenderer::MeshRenderer(const TriMesh& mesh, const TriMesh* overlay, double crease_angle_deg)
    : impl_(std::make_unique<Impl>()) {
  Stopwatch watch;
  impl_->layers.push_back(make_layer(mesh, crease_angle_deg, "the mesh to render"));
  impl_->box = bounding_box(mesh);
  if (overlay) {
    impl_->layers.push_back(make_layer(*overlay, crease_angle_deg, "the overlay mesh"));
    const BoundingBox b = bounding_box(*overlay);
    impl_->box.min = impl_->box.min.cwiseMin(b.min);
    impl_->box.max = impl_->box.max.cwiseMax(b.max);
  }
  impl_->stage_seconds.push_back({"corner normals", watch.lap()});
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw SolverError("Embree device could not be created");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  // A renderer casts a few million rays at most: Embree's fast (Morton) build beats the default
  // one there (1M triangles: about 0.2 s instead of 0.6 s, rays barely slower).
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_LOW);
  for (size_t id = 0; id < impl_->layers.size(); ++id) {
    Layer& l = impl_->layers[id];
    RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, l.vertices.data(), 0, 3 * sizeof(float),
                               (l.vertices.size() - 1) / 3);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, l.indices.data(), 0, 3 * sizeof(unsigned),
                               l.indices.size() / 3);
    rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_LOW);
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(impl_->scene, g, static_cast<unsigned>(id));
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE) throw SolverError("Embree could not build the scene");
  impl_->stage_seconds.push_back({"ray-tracing structure", watch.lap()});
}

MeshRenderer::~MeshRenderer() = default;
MeshRenderer::MeshRenderer(MeshRenderer&&) noexcept = default;
MeshRenderer& MeshRenderer::operator=(MeshRenderer&&) noexcept = default;

BoundingBox MeshRenderer::bounds() const { return impl_->box; }
const std::vector<std::pair<std::string, double>>& MeshRenderer::stage_seconds() const { return impl_->stage_seconds; }

Image MeshRenderer::render(const RenderOptions& o) const {
  if (o.supersample < 0 || o.supersample > 4) throw InvalidInput("supersample must be in 0..4");
  if (!(o.wire_width_px >= 0.0 && std::isfinite(o.wire_width_px))) throw InvalidInput("wire width must be finite and >= 0");
  const Camera cam = fit_camera(o.frame ? *o.frame : impl_->box, o);
  Image image(o.width, o.height, o.background);

  const Eigen::Vector3f eye = cam.eye.cast<float>(), fwd = cam.forward.cast<float>(), right = cam.right.cast<float>(),
                        up = cam.up.cast<float>();
  // Light from above the camera's left shoulder; Blinn–Phong half vector per sample.
  const Eigen::Vector3f light = (-fwd + 0.6f * up - 0.45f * right).normalized();
  const std::array<Eigen::Vector3f, 2> albedo = {
      Eigen::Vector3f(o.color.r, o.color.g, o.color.b) / 255.0f,
      Eigen::Vector3f(o.overlay_color.r, o.overlay_color.g, o.overlay_color.b) / 255.0f};
  const Eigen::Vector3f wire = Eigen::Vector3f(o.wire_color.r, o.wire_color.g, o.wire_color.b) / 255.0f;
  const Eigen::Vector3f bg = Eigen::Vector3f(o.background.r, o.background.g, o.background.b) / 255.0f;
  const int s = o.supersample > 0 ? o.supersample : (static_cast<long>(o.width) * o.height <= 1000000L ? 2 : 1);
  const float inv_f = static_cast<float>(1.0 / cam.focal_px);
  const float half_wire = static_cast<float>(0.5 * o.wire_width_px);
  const float cx = 0.5f * o.width, cy = 0.5f * o.height;
  const Impl& im = *impl_;

  if (o.threads < 0) throw InvalidInput("threads must be >= 0");
  // Colour of one sample whose ray d hit (geometry, primitive, u, v) at depth t.
  auto shade = [&](const Eigen::Vector3f& d, unsigned geom, unsigned prim, float u, float v, float t,
                   const Eigen::Vector3f& ng) -> Eigen::Vector3f {
    const Layer& l = im.layers[geom];
    const size_t f = prim;
    const float b[3] = {1.0f - u - v, u, v};
    Eigen::Vector3f n = Eigen::Vector3f::Zero();
    for (int k = 0; k < 3; ++k) n += b[k] * Eigen::Map<const Eigen::Vector3f>(&l.normals[3 * l.corner_group[3 * f + k]]);
    if (n.squaredNorm() < 1e-20f) n = ng;
    n.normalize();
    const Eigen::Vector3f view = -d.normalized();
    if (n.dot(view) < 0.0f) n = -n;  // seen from behind
    const float diffuse = std::max(0.0f, n.dot(light));
    const float spec = std::pow(std::max(0.0f, n.dot((light + view).normalized())), 40.0f);
    Eigen::Vector3f c = albedo[std::min<unsigned>(geom, 1)] * (0.22f + 0.78f * diffuse) + Eigen::Vector3f::Constant(0.18f * spec);
    if (o.wireframe) {
      const float px = t * inv_f;  // world size of one pixel at this depth
      // Distance to the nearest edge: b_k times the height over the edge opposite corner k.
      Eigen::Vector3f p[3];
      for (int k = 0; k < 3; ++k) p[k] = Eigen::Map<const Eigen::Vector3f>(&l.vertices[3 * l.indices[3 * f + k]]);
      const float twice_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
      float dist = std::numeric_limits<float>::infinity();
      for (int k = 0; k < 3; ++k) {
        const float edge = (p[(k + 2) % 3] - p[(k + 1) % 3]).norm();
        if (edge > 0.0f) dist = std::min(dist, b[k] * twice_area / edge);
      }
      if (dist <= half_wire * px) c = wire;
    }
    return c;
  };

  // A row's samples in a fixed order (pixel, sub-row, sub-column), cast 8 at a time as coherent
  // packets; each sample's colour depends only on its own ray.
  const int per_pixel = s * s;
  const int row_samples = o.width * per_pixel;
  auto shade_rows = [&](const tbb::blocked_range<int>& rows) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    std::vector<Eigen::Vector3f> sums(o.width);
    std::array<Eigen::Vector3f, 8> dirs;
    for (int y = rows.begin(); y != rows.end(); ++y) {
      std::fill(sums.begin(), sums.end(), Eigen::Vector3f::Zero());
      for (int first = 0; first < row_samples; first += 8) {
        alignas(32) int valid[8];
        RTCRayHit8 rh;
        for (int k = 0; k < 8; ++k) {
          const int q = first + k;
          valid[k] = q < row_samples ? -1 : 0;
          const int x = q < row_samples ? q / per_pixel : 0, sub = q % per_pixel, i = sub % s, j = sub / s;
          const float sx = (x + (i + 0.5f) / s - cx) * inv_f, sy = (y + (j + 0.5f) / s - cy) * inv_f;
          dirs[k] = fwd + sx * right - sy * up;  // d · forward = 1: t is the depth
          rh.ray.org_x[k] = eye.x(), rh.ray.org_y[k] = eye.y(), rh.ray.org_z[k] = eye.z();
          rh.ray.dir_x[k] = dirs[k].x(), rh.ray.dir_y[k] = dirs[k].y(), rh.ray.dir_z[k] = dirs[k].z();
          rh.ray.tnear[k] = 0.0f;
          rh.ray.tfar[k] = std::numeric_limits<float>::infinity();
          rh.ray.time[k] = 0.0f;
          rh.ray.mask[k] = 0xffffffffu;
          rh.ray.id[k] = static_cast<unsigned>(k);
          rh.ray.flags[k] = 0;
          rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
          rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect8(valid, im.scene, &context, &rh);
        for (int k = 0; k < 8 && first + k < row_samples; ++k) {
          const int x = (first + k) / per_pixel;
          if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {
            sums[x] += bg;
          } else {
            sums[x] += shade(dirs[k], rh.hit.geomID[k], rh.hit.primID[k], rh.hit.u[k], rh.hit.v[k], rh.ray.tfar[k],
                             Eigen::Vector3f(rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]));
          }
        }
      }
      for (int x = 0; x < o.width; ++x) {
        const Eigen::Vector3f mean = sums[x] / static_cast<float>(per_pixel);
        Color out;
        out.r = static_cast<std::uint8_t>(std::lround(std::clamp(mean.x(), 0.0f, 1.0f) * 255.0f));
        out.g = static_cast<std::uint8_t>(std::lround(std::clamp(mean.y(), 0.0f, 1.0f) * 255.0f));
        out.b = static_cast<std::uint8_t>(std::lround(std::clamp(mean.z(), 0.0f, 1.0f) * 255.0f));
        image.set(x, y, out);
      }
    }
  };
  tbb::task_arena arena(o.threads > 0 ? o.threads : tbb::task_arena::automatic);
  arena.execute([&] { tbb::parallel_for(tbb::blocked_range<int>(0, o.height), shade_rows); });
  return image;
}

Image render(const TriMesh& mesh, const RenderOptions& options, const TriMesh* overlay) {
  return MeshRenderer(mesh, overlay, options.crease_angle_deg).render(options);
}

}  // namespace mm
