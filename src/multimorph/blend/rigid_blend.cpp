// Rotation-aware blending (REFERENCE §13): per-triangle rotations and stretches, blended in log
// space, then one Poisson solve on the base's connectivity.
#include "multimorph/blend/rigid_blend.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <queue>

#include "multimorph/blend/detail/blend_checks.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/rotation.h"
#include "multimorph/core/topology.h"
#include "multimorph/param/laplacian.h"

namespace mm {

namespace {

// One object's deformation of one triangle relative to the base: log R (axis × angle) and the
// symmetric stretch S, stored as S − I (zero for the base). A triangle the object collapses has
// no rotation and keeps its whole in-plane map there, which is not symmetric.
struct TriangleDeformation {
  Vec3 log_rotation = Vec3::Zero();
  Mat3 stretch_minus_identity = Mat3::Zero();
  bool collapsed = false;
};

// The same as each blend reads it, in single precision and with S's symmetry: 9 floats per object
// and triangle, the most of a blend's reads (their rounding, 6e-8 relative, is far below the
// solve's tolerance): log R, then S − I as xx, yy, zz, xy, xz, yz. Stored by blocks of kLanes
// triangles, per object and entry one float per triangle of the block, so that a blend's sums and
// the rotations after them are plain loops over the block that the compiler vectorizes.
constexpr int kPackedSize = 9, kLanes = 16;
using Lanes = std::array<float, kLanes>;  // one value per triangle of a block

// What the packed layout leaves out of a collapsed triangle's map M: the vector a with [a]× = ½ (M − Mᵀ).
struct CollapsedSkew {
  int face = 0, other = 0;  // other: the object's index among the non-base objects
  Eigen::Vector3f skew;
};

// The frame [e1, e2, n̂] of a triangle: its two edges from corner 0 and its unit normal (so that
// the deformation gradient does not stretch along the normal). Returns false when degenerate.
bool triangle_frame(const Vec3& a, const Vec3& b, const Vec3& c, Mat3& frame) {
  const Vec3 e1 = b - a, e2 = c - a, n = e1.cross(e2);
  const double area2 = n.norm();
  if (!(area2 > 1e-300) || !std::isfinite(area2)) return false;
  frame.col(0) = e1;
  frame.col(1) = e2;
  frame.col(2) = n / area2;
  return true;
}

Vec3 rotation_log(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();  // angle in [0, π]
}

// The representative of the same rotation as `log` (log + 2πk·axis, k = −1, 0, 1) closest to
// `reference`: neighbouring triangles then agree, and a turn past 180° is not split in two.
Vec3 closest_branch(const Vec3& log, const Vec3& reference) {
  const double angle = log.norm();
  if (angle < 1e-12) return log;
  const Vec3 turn = (2 * std::numbers::pi / angle) * log;
  Vec3 best = log;
  for (const Vec3& candidate : {Vec3(log + turn), Vec3(log - turn)})
    if ((candidate - reference).squaredNorm() < (best - reference).squaredNorm()) best = candidate;
  return best;
}

}  // namespace

struct RigidBlender::Impl {
  int base = 0, objects = 0, vertices = 0, faces = 0;
  std::vector<Vec3> centroids;           // #N vertex means (the blend's translation)
  int blocks = 0;                        // ⌈#F / kLanes⌉
  std::vector<float> deform;             // per block, per object but the base, per entry: kLanes floats (zero past #F)
  std::vector<CollapsedSkew> collapsed;  // sorted by face; empty unless an object collapses a triangle
  // CSR over the vertices: the triangles f at each vertex v and, per such corner, Σ over the
  // triangle's other corners j of ½ cot (the angle opposite edge v–j) (p_v − p_j) on the base, so
  // that v's right-hand side is Σ T_f · this (single precision: read once per blend, in order).
  std::vector<int> vertex_corner_offsets, corner_faces;
  std::vector<Eigen::Vector3f> corner_edges;
  SparseCholesky solver{SparseCholesky::Ordering::least_fill};  // the cotangent Laplacian, vertex 0 pinned
};

RigidBlender::RigidBlender(const CompatibleSet& set, int base) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.objects = set.num_objects();
  if (m.objects == 0 || set.num_vertices() < 3 || set.triangles.empty())
    throw InvalidInput("rigid blend: the set is empty");
  if (base < 0 || base >= m.objects)
    throw InvalidInput("base object " + std::to_string(base) + " is out of range (" + std::to_string(m.objects) +
                       " objects)");
  m.base = base;
  m.vertices = set.num_vertices();
  m.faces = static_cast<int>(set.triangles.size());
  const std::vector<Tri>& triangles = set.triangles;
  const std::vector<Vec3>& base_positions = set.shapes[base];
  const TriMesh base_mesh{base_positions, triangles};
  const MeshTopology topo = build_topology(base_mesh);
  for (const auto& shape : set.shapes) {
    Vec3 c = Vec3::Zero();
    for (const Vec3& p : shape) c += p;
    m.centroids.push_back(c / m.vertices);
  }

  // Cotangent weights of the base per corner, split by triangle for the right-hand side (unlike
  // cotangent_weights, a degenerate corner weighs 0: a collapsed base triangle adds no stiffness).
  std::vector<std::array<double, 3>> cot_half(m.faces);  // ½ cot of each corner's angle (weighs the opposite edge)
  tbb::parallel_for(0, m.faces, [&](int f) {
    for (int c = 0; c < 3; ++c) {
      const Vec3& p = base_positions[triangles[f][c]];
      const Vec3 u = base_positions[triangles[f][(c + 1) % 3]] - p;
      const Vec3 v = base_positions[triangles[f][(c + 2) % 3]] - p;
      const double s = u.cross(v).norm();
      const double cot = s > 0 ? u.dot(v) / s : 0.0;
      cot_half[f][c] = 0.5 * std::clamp(std::isfinite(cot) ? cot : 0.0, -1e5, 1e5);
    }
  });
  m.vertex_corner_offsets = topo.vertex_face_offsets;
  m.corner_faces.resize(topo.vertex_faces.size());
  m.corner_edges.resize(topo.vertex_faces.size());
  tbb::parallel_for(0, static_cast<int>(topo.vertex_faces.size()), [&](int k) {
    const int f = topo.vertex_faces[k] / 3, c = topo.vertex_faces[k] % 3;
    // edge v–j is opposite corner c+2, edge v–l opposite corner c+1
    const Vec3& v = base_positions[triangles[f][c]];
    const Vec3& j = base_positions[triangles[f][(c + 1) % 3]];
    const Vec3& l = base_positions[triangles[f][(c + 2) % 3]];
    m.corner_faces[k] = f;
    m.corner_edges[k] = (cot_half[f][(c + 2) % 3] * (v - j) + cot_half[f][(c + 1) % 3] * (v - l)).cast<float>();
  });
  // Their sums per edge make the Laplacian; vertex 0 is pinned (its row and column dropped).
  std::vector<double> edge_weights(topo.edges.size(), 0.0);
  for (int f = 0; f < m.faces; ++f)
    for (int c = 0; c < 3; ++c) edge_weights[topo.halfedge_edge[3 * f + (c + 1) % 3]] += cot_half[f][c];
  const Eigen::SparseMatrix<double> full = laplacian_matrix(m.vertices, topo.edges, edge_weights);
  const Eigen::SparseMatrix<double> L = full.bottomRightCorner(m.vertices - 1, m.vertices - 1);
  m.solver.factorize(L);

  // Every object's rotation and stretch per triangle.
  std::vector<TriangleDeformation> deform(static_cast<size_t>(m.faces) * m.objects);
  tbb::parallel_for(0, m.faces, [&](int f) {
    const Tri& t = triangles[f];
    Mat3 frame0, frame;
    if (!triangle_frame(base_positions[t[0]], base_positions[t[1]], base_positions[t[2]], frame0)) return;
    const Mat3 inverse0 = frame0.inverse();
    for (int i = 0; i < m.objects; ++i) {
      if (i == base) continue;
      const auto& P = set.shapes[i];
      if (!triangle_frame(P[t[0]], P[t[1]], P[t[2]], frame)) {  // collapsed: its in-plane map, no rotation
        Mat3 edges = Mat3::Zero();
        edges.col(0) = P[t[1]] - P[t[0]];
        edges.col(1) = P[t[2]] - P[t[0]];
        TriangleDeformation& d = deform[static_cast<size_t>(f) * m.objects + i];
        d.stretch_minus_identity = edges * inverse0 - Mat3::Identity();
        d.collapsed = true;
        continue;
      }
      Mat3 S;
      const Mat3 R = closest_rotation(frame * inverse0, &S);  // det > 0: the frames' determinants are doubled areas
      TriangleDeformation& d = deform[static_cast<size_t>(f) * m.objects + i];
      d.log_rotation = rotation_log(R);
      d.stretch_minus_identity = S - Mat3::Identity();
    }
  });

  // Consistent rotation angles: per object, from the least-turned triangle outward (breadth first
  // over edge-adjacent triangles), each triangle takes the branch closest to its parent's.
  tbb::parallel_for(0, m.objects, [&](int i) {
    if (i == base) return;
    auto log_of = [&](int f) -> Vec3& { return deform[static_cast<size_t>(f) * m.objects + i].log_rotation; };
    std::vector<char> seen(m.faces, 0);
    int least = 0;
    for (int f = 1; f < m.faces; ++f)
      if (log_of(f).squaredNorm() < log_of(least).squaredNorm()) least = f;
    for (int k = -1; k < m.faces; ++k) {  // the least-turned triangle's piece first, then any other
      const int start = k < 0 ? least : k;
      if (seen[start]) continue;
      std::queue<int> queue;
      queue.push(start);
      seen[start] = 1;
      while (!queue.empty()) {
        const int f = queue.front();
        queue.pop();
        for (int k = 0; k < 3; ++k) {
          const int h = topo.twin[3 * f + k];
          if (h < 0 || seen[h / 3]) continue;
          seen[h / 3] = 1;
          log_of(h / 3) = closest_branch(log_of(h / 3), log_of(f));
          queue.push(h / 3);
        }
      }
    }
  });

  m.blocks = (m.faces + kLanes - 1) / kLanes;
  m.deform.assign(static_cast<size_t>(m.blocks) * (m.objects - 1) * kPackedSize * kLanes, 0.0f);
  tbb::parallel_for(0, m.faces, [&](int f) {
    float* packed = &m.deform[static_cast<size_t>(f / kLanes) * (m.objects - 1) * kPackedSize * kLanes + f % kLanes];
    for (int i = 0; i < m.objects; ++i) {
      if (i == base) continue;
      const TriangleDeformation& d = deform[static_cast<size_t>(f) * m.objects + i];
      const Mat3& M = d.stretch_minus_identity;
      const std::array<double, kPackedSize> entries{
          d.log_rotation[0],         d.log_rotation[1],         d.log_rotation[2],        M(0, 0), M(1, 1), M(2, 2),
          0.5 * (M(0, 1) + M(1, 0)), 0.5 * (M(0, 2) + M(2, 0)), 0.5 * (M(1, 2) + M(2, 1))};
      for (int q = 0; q < kPackedSize; ++q) packed[q * kLanes] = static_cast<float>(entries[q]);
      packed += kPackedSize * kLanes;
    }
  });
  for (int f = 0; f < m.faces; ++f)
    for (int i = 0, other = 0; i < m.objects; ++i) {
      if (i == base) continue;
      const TriangleDeformation& d = deform[static_cast<size_t>(f) * m.objects + i];
      const Mat3& M = d.stretch_minus_identity;
      if (d.collapsed)
        m.collapsed.push_back(
            {f, other, Vec3(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1)).cast<float>() / 2});
      ++other;
    }
}

RigidBlender::~RigidBlender() = default;
RigidBlender::RigidBlender(RigidBlender&&) noexcept = default;
RigidBlender& RigidBlender::operator=(RigidBlender&&) noexcept = default;

int RigidBlender::base() const { return impl_->base; }
int RigidBlender::num_objects() const { return impl_->objects; }
int RigidBlender::num_vertices() const { return impl_->vertices; }

std::vector<Vec3> RigidBlender::positions(std::span<const double> weights, const BlendOptions& options) const {
  const Impl& m = *impl_;
  if (static_cast<int>(weights.size()) != m.objects)
    throw InvalidInput("expected " + std::to_string(m.objects) + " weights, got " + std::to_string(weights.size()));
  if (options.base != m.base)
    throw InvalidInput("this rigid blender was prepared for base " + std::to_string(m.base) + ", not " +
                       std::to_string(options.base));
  if (!options.masks.empty())
    throw InvalidInput("masks apply to the linear blend only");  // whatever options.method says
  return positions_for_coefficients(relative_coefficients(weights, options));
}

std::vector<Vec3> RigidBlender::positions_for_coefficients(std::span<const double> coefficients) const {
  const Impl& m = *impl_;
  if (static_cast<int>(coefficients.size()) != m.objects)
    throw InvalidInput("expected " + std::to_string(m.objects) + " coefficients, got " +
                       std::to_string(coefficients.size()));
  std::vector<double> c(coefficients.begin(), coefficients.end());
  c[m.base] = 0.0;
  for (int i = 0; i < m.objects; ++i)
    if (!std::isfinite(c[i])) throw InvalidInput("coefficient " + std::to_string(i) + " is not finite");

  // Each triangle's blended gradient T = exp(Σ c_i log R_i) (I + Σ c_i (S_i − I)).
  std::vector<float> others;  // the coefficients in deform's order, in the precision they are summed in
  for (int i = 0; i < m.objects; ++i)
    if (i != m.base) others.push_back(static_cast<float>(c[i]));
  std::vector<std::pair<int, float>> active;  // the non-zero ones: (index in deform's order, c_i)
  for (int i = 0; i < static_cast<int>(others.size()); ++i)
    if (others[i] != 0.0f) active.emplace_back(i, others[i]);
  std::vector<Eigen::Matrix3f> gradients(m.faces);  // T per triangle
  const size_t block_size = others.size() * kPackedSize * kLanes;
  tbb::parallel_for(tbb::blocked_range<int>(0, m.blocks), [&](const tbb::blocked_range<int>& range) {
    for (int block = range.begin(); block < range.end(); ++block) {
      const int first = block * kLanes, count = std::min(kLanes, m.faces - first);
      // Σ c_i (log R_i, S_i − I) per entry of the packed layout (a few ulps of 6e-8 on top of the
      // storage's own rounding).
      std::array<Lanes, kPackedSize> sum{};
      const float* d = &m.deform[block * block_size];
      for (const auto& [i, ci] : active)
        for (int q = 0; q < kPackedSize; ++q) {
          const float* entry = d + (static_cast<size_t>(i) * kPackedSize + q) * kLanes;
          for (int j = 0; j < kLanes; ++j) sum[q][j] += ci * entry[j];
        }
      std::array<Lanes, 3> skew{};  // Σ c_i a_i
      auto collapsed = std::lower_bound(m.collapsed.begin(), m.collapsed.end(), first,
                                        [](const CollapsedSkew& c, int face) { return c.face < face; });
      for (; collapsed != m.collapsed.end() && collapsed->face < first + count; ++collapsed)
        for (int k = 0; k < 3; ++k) skew[k][collapsed->face - first] += others[collapsed->other] * collapsed->skew[k];
      // exp of the log as a unit quaternion (w, v) = (cos ½θ, sin ½θ · log/θ): no cancellation at
      // small θ (single precision, vectorized: scalar double sincos was a third of this pass).
      using Column = Eigen::Array<float, kLanes, 1>;
      const Eigen::Map<const Column> lx(sum[0].data()), ly(sum[1].data()), lz(sum[2].data());
      const Column angle = (lx.square() + ly.square() + lz.square()).sqrt();
      const Column half = 0.5f * angle;
      const Column w = half.cos();
      const Column scale = (angle > 1e-6f).select(half.sin() / angle, 0.5f);
      const Column x = scale * lx, y = scale * ly, z = scale * lz;
      // T = R S, R from the quaternion, S = I + the symmetric part + [a]×.
      const std::array<Column, 9> R{1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                                    2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                                    2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
      const auto lane = [](const Lanes& l) { return Eigen::Map<const Column>(l.data()); };
      const Column s_xx = 1 + lane(sum[3]), s_yy = 1 + lane(sum[4]), s_zz = 1 + lane(sum[5]);
      const Column s_xy = lane(sum[6]), s_xz = lane(sum[7]), s_yz = lane(sum[8]);
      const Column a_x = lane(skew[0]), a_y = lane(skew[1]), a_z = lane(skew[2]);
      const std::array<Column, 9> S{s_xx,       s_xy - a_z, s_xz + a_y, s_xy + a_z, s_yy,
                                    s_yz - a_x, s_xz - a_y, s_yz + a_x, s_zz};  // by rows
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          const Column t = R[3 * r] * S[c] + R[3 * r + 1] * S[3 + c] + R[3 * r + 2] * S[6 + c];
          for (int j = 0; j < count; ++j) gradients[first + j](r, c) = t[j];
        }
    }
  });

  // The right-hand side: per vertex, Σ over its triangles of T times the corner's edge term.
  Eigen::MatrixXd b(m.vertices - 1, 3);
  tbb::parallel_for(1, m.vertices, [&](int v) {
    Vec3 sum = Vec3::Zero();
    for (int k = m.vertex_corner_offsets[v]; k < m.vertex_corner_offsets[v + 1]; ++k)
      sum += (gradients[m.corner_faces[k]] * m.corner_edges[k]).cast<double>();
    b.row(v - 1) = sum.transpose();
  });
  const Eigen::MatrixXd x = m.solver.solve(b);

  // Vertex 0 was pinned at the origin: move the result so its centroid is the linear blend's.
  Vec3 target = m.centroids[m.base];
  for (int i = 0; i < m.objects; ++i) target += c[i] * (m.centroids[i] - m.centroids[m.base]);
  const Vec3 shift = target - x.colwise().sum().transpose() / m.vertices;
  std::vector<Vec3> out(m.vertices);
  out[0] = shift;
  for (int v = 1; v < m.vertices; ++v) out[v] = x.row(v - 1).transpose() + shift;
  return out;
}

}  // namespace mm
