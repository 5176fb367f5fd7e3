#include "multimorph/compat/detail/convex_cell.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mm::detail {

void triangulate_convex_cell(std::vector<int> poly, const std::vector<Vec3>& dir, std::vector<Tri>& out) {
  std::rotate(poly.begin(), std::min_element(poly.begin(), poly.end()), poly.end());
  const int k = static_cast<int>(poly.size());
  if (k == 3) {
    out.push_back({poly[0], poly[1], poly[2]});
    return;
  }
  auto min_angle = [&](int i, int j, int l) {
    const Vec3& a = dir[poly[i]];
    const Vec3& b = dir[poly[j]];
    const Vec3& c = dir[poly[l]];
    auto angle = [](const Vec3& u, const Vec3& v) { return std::atan2(u.cross(v).norm(), u.dot(v)); };
    return std::min({angle(b - a, c - a), angle(c - b, a - b), angle(a - c, b - c)});
  };
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // best[i][j]: best smallest angle over triangulations of the sub-polygon i..j.
  std::vector<double> best(k * k, kInf);
  std::vector<int> split(k * k, -1);
  for (int len = 2; len < k; ++len)
    for (int i = 0; i + len < k; ++i) {
      const int j = i + len;
      double b = -1;
      for (int m = i + 1; m < j; ++m) {
        const double q =
            std::min({min_angle(i, m, j), m - i > 1 ? best[i * k + m] : kInf, j - m > 1 ? best[m * k + j] : kInf});
        if (q > b) b = q, split[i * k + j] = m;
      }
      best[i * k + j] = b;
    }
  auto emit = [&](auto&& self, int i, int j) -> void {
    if (j - i < 2) return;
    const int m = split[i * k + j];
    out.push_back({poly[i], poly[m], poly[j]});
    self(self, i, m);
    self(self, m, j);
  };
  emit(emit, 0, k - 1);
}

}  // namespace mm::detail
