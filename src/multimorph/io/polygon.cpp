// Polygon triangulation for the readers: ear clipping in the polygon's best-fit plane.
#include <array>
#include <cmath>

#include "multimorph/io/detail/readers.h"

namespace mm::detail {

void triangulate_polygon(std::span<const int> polygon, std::span<const Vec3> positions, std::vector<Tri>& out) {
  const int n = static_cast<int>(polygon.size());
  if (n < 3) return;
  if (n == 3) {
    out.push_back({polygon[0], polygon[1], polygon[2]});
    return;
  }
  const auto fan = [&] {
    for (int i = 1; i + 1 < n; ++i) out.push_back({polygon[0], polygon[i], polygon[i + 1]});
  };
  // Ear clipping is O(n^2) per polygon; beyond this many corners a fan keeps reading linear.
  constexpr int kMaxEarClip = 64;
  if (n > kMaxEarClip) return fan();

  // Newell's normal (twice the vector area), relative to the first corner for accuracy.
  const Vec3& origin = positions[polygon[0]];
  Vec3 normal = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    normal += (positions[polygon[i]] - origin).cross(positions[polygon[(i + 1) % n]] - origin);
  }
  if (!(normal.squaredNorm() > 0.0) || !normal.allFinite()) return fan();
  int axis = 0;
  normal.cwiseAbs().maxCoeff(&axis);
  int u = (axis + 1) % 3, v = (axis + 2) % 3;
  if (normal[axis] < 0) std::swap(u, v);  // polygon counter-clockwise in (u, v)

  std::array<double, kMaxEarClip> x{}, y{};
  std::array<int, kMaxEarClip> prev{}, next{};
  for (int i = 0; i < n; ++i) {
    x[i] = positions[polygon[i]][u] - origin[u];
    y[i] = positions[polygon[i]][v] - origin[v];
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  const auto orient = [&](int a, int b, int c) {
    return (x[b] - x[a]) * (y[c] - y[a]) - (y[b] - y[a]) * (x[c] - x[a]);
  };
  const auto same = [&](int a, int b) { return x[a] == x[b] && y[a] == y[b]; };
  const auto is_ear = [&](int a, int b, int c) {
    if (orient(a, b, c) <= 0) return false;
    for (int k = next[c]; k != a; k = next[k]) {
      if (same(k, a) || same(k, b) || same(k, c)) continue;
      if (orient(a, b, k) >= 0 && orient(b, c, k) >= 0 && orient(c, a, k) >= 0) return false;
    }
    return true;
  };
  const auto emit = [&](int a, int b, int c) { out.push_back({polygon[a], polygon[b], polygon[c]}); };

  int remaining = n, i = 0, misses = 0;
  while (remaining > 3) {
    const int a = prev[i], c = next[i];
    // A full round without an ear means a self-intersecting or degenerate polygon: clip anyway.
    if (is_ear(a, i, c) || ++misses >= remaining) {
      emit(a, i, c);
      next[a] = c;
      prev[c] = a;
      --remaining;
      misses = 0;
    }
    i = c;
  }
  emit(prev[i], i, next[i]);
}

}  // namespace mm::detail
