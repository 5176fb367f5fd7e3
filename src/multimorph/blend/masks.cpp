// Vertex masks: a selection widened by a falloff along edge paths, and the mask file format.
#include "multimorph/blend/masks.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <queue>
#include <sstream>

#include "multimorph/core/errors.h"

namespace mm {

std::vector<double> vertex_mask(const TriMesh& base, const MaskSpec& spec) {
  const int nv = base.num_vertices();
  if (!(std::isfinite(spec.radius) && spec.radius >= 0.0))
    throw InvalidInput("mask falloff radius must be finite and >= 0");
  std::map<double, std::vector<int>> by_weight;  // one multi-source search per distinct weight (exact max)
  for (const auto& [v, w] : spec.selection) {
    if (v < 0 || v >= nv)
      throw InvalidInput("mask vertex " + std::to_string(v) + " is out of range (" + std::to_string(nv) + " vertices)");
    if (!(w >= 0.0 && w <= 1.0))
      throw InvalidInput("mask weight of vertex " + std::to_string(v) + " is outside [0, 1]");
    by_weight[w].push_back(v);
  }
  std::vector<double> mask(nv, 0.0);
  for (const auto& [v, w] : spec.selection) mask[v] = std::max(mask[v], w);
  if (spec.radius == 0.0) return mask;

  std::vector<std::vector<std::pair<int, double>>> adjacency(nv);
  for (const Tri& t : base.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a < 0 || b < 0 || a >= nv || b >= nv) continue;
      const double len = (base.positions[a] - base.positions[b]).norm();
      adjacency[a].push_back({b, len});
      adjacency[b].push_back({a, len});  // both directions: an open mesh's boundary edges too
    }
  auto profile = [&](double t) { return spec.falloff == Falloff::linear ? t : t * t * (3.0 - 2.0 * t); };
  std::vector<double> dist(nv);
  for (const auto& [w, sources] : by_weight) {
    if (w == 0.0) continue;
    std::fill(dist.begin(), dist.end(), std::numeric_limits<double>::infinity());
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    for (int s : sources) {
      dist[s] = 0.0;
      queue.push({0.0, s});
    }
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > dist[v]) continue;
      mask[v] = std::max(mask[v], w * profile(1.0 - d / spec.radius));
      for (const auto& [u, len] : adjacency[v]) {
        const double du = d + len;
        if (du < dist[u] && du < spec.radius) {
          dist[u] = du;
          queue.push({du, u});
        }
      }
    }
  }
  return mask;
}

MaskSpec parse_mask(std::string_view text, std::string_view source) {
  MaskSpec spec;
  bool have_falloff = false;
  std::map<int, int> listed;  // vertex -> line
  int line_no = 0;
  std::size_t pos = 0;
  auto fail = [&](const std::string& what) -> void {
    throw IoError(std::string(source) + ":" + std::to_string(line_no) + ": " + what);
  };
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string line(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream in(line);
    std::vector<std::string> tok;
    for (std::string t; in >> t;) tok.push_back(t);
    if (tok.empty()) continue;
    auto number = [&](const std::string& s, double& x) {
      const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
      return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(x);
    };
    if (tok[0] == "falloff") {
      if (have_falloff) fail("falloff given twice");
      have_falloff = true;
      if (tok.size() < 2 || tok.size() > 3 || !number(tok[1], spec.radius) || spec.radius < 0.0)
        fail("expected 'falloff RADIUS [linear|smooth]' with RADIUS >= 0");
      if (tok.size() == 3) {
        if (tok[2] == "linear")
          spec.falloff = Falloff::linear;
        else if (tok[2] == "smooth")
          spec.falloff = Falloff::smooth;
        else
          fail("unknown falloff profile '" + tok[2] + "' (linear, smooth)");
      }
      continue;
    }
    if (tok.size() > 2) fail("expected 'INDEX [WEIGHT]'");
    int v = -1;
    const auto [ptr, ec] = std::from_chars(tok[0].data(), tok[0].data() + tok[0].size(), v);
    if (ec != std::errc() || ptr != tok[0].data() + tok[0].size() || v < 0)
      fail("'" + tok[0] + "' is not a vertex index (a non-negative integer)");
    double w = 1.0;
    if (tok.size() == 2 && (!number(tok[1], w) || w < 0.0 || w > 1.0))
      fail("weight '" + tok[1] + "' is not a number in [0, 1]");
    if (const auto it = listed.find(v); it != listed.end())
      fail("vertex " + std::to_string(v) + " already listed on line " + std::to_string(it->second));
    listed[v] = line_no;
    spec.selection.push_back({v, w});
  }
  return spec;
}

MaskSpec read_mask(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open the mask file");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw IoError(path.string() + ": read error");
  return parse_mask(s.str(), path.string());
}

}  // namespace mm
