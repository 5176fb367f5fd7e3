// The animated set as a glTF 2.0 binary, written directly (JSON chunk by nlohmann_json, the
// binary chunk streamed from the arrays) so that a large set is not copied into one buffer.
#include "multimorph/io/anim_gltf.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "multimorph/core/errors.h"
#include "multimorph/core/normals.h"
#include "multimorph/io/atomic_file.h"

namespace mm {
namespace {

using json = nlohmann::json;

constexpr int kFloat = 5126;
constexpr int kUint = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

// The BIN chunk: owned arrays laid out at 4-byte aligned offsets, written in one pass.
class Bin {
 public:
  //! Stores `data`; returns the index of a new buffer view over it.
  template <class T>
  int add(std::vector<T> data, json& views, int target = 0) {
    auto owner = std::make_shared<std::vector<T>>(std::move(data));
    const std::size_t bytes = owner->size() * sizeof(T);
    json view = {{"buffer", 0}, {"byteOffset", size_}, {"byteLength", bytes}};
    if (target != 0) view["target"] = target;
    views.push_back(std::move(view));
    parts_.push_back({owner->data(), bytes});
    owners_.push_back(std::move(owner));
    size_ += (bytes + 3) & ~std::size_t{3};
    return static_cast<int>(views.size()) - 1;
  }
  [[nodiscard]] std::size_t size() const { return size_; }
  void write(ByteSink& file) const {
    static const char zeros[4] = {};
    for (const auto& [data, bytes] : parts_) {
      file.write(data, bytes);
      file.write(zeros, ((bytes + 3) & ~std::size_t{3}) - bytes);
    }
  }

 private:
  std::vector<std::pair<const void*, std::size_t>> parts_;
  std::vector<std::shared_ptr<void>> owners_;
  std::size_t size_ = 0;
};

json min_max(const std::vector<float>& xyz, json accessor) {
  float lo[3] = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                 std::numeric_limits<float>::infinity()};
  float hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (std::size_t i = 0; i < xyz.size(); i += 3)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], xyz[i + k]);
      hi[k] = std::max(hi[k], xyz[i + k]);
    }
  accessor["min"] = {lo[0], lo[1], lo[2]};
  accessor["max"] = {hi[0], hi[1], hi[2]};
  return accessor;
}

// A VEC3 float accessor of #V deltas, dense, or sparse when 16 bytes per moved vertex beat 12
// per vertex; prepared in parallel, its arrays go into the BIN chunk afterwards (add_to).
struct DeltaAccessor {
  json accessor;                     //!< without buffer views
  std::vector<float> dense;          //!< #V × 3 when dense
  std::vector<std::uint32_t> moved;  //!< sparse indices (none: all zeros, no bufferView)
  std::vector<float> values;         //!< sparse values, #moved × 3

  DeltaAccessor(std::vector<float> delta, bool allow_sparse, bool bounds) {
    const std::size_t nv = delta.size() / 3;
    accessor = {{"componentType", kFloat}, {"type", "VEC3"}, {"count", nv}};
    if (bounds) accessor = min_max(delta, std::move(accessor));
    const auto is_moved = [&](std::size_t v) {
      return delta[3 * v] != 0.0f || delta[3 * v + 1] != 0.0f || delta[3 * v + 2] != 0.0f;
    };
    std::size_t count = 0;
    if (allow_sparse)
      for (std::size_t v = 0; v < nv; ++v) count += is_moved(v);
    if (!allow_sparse || 16 * count >= 12 * nv) {
      dense = std::move(delta);
      return;
    }
    moved.reserve(count);
    values.reserve(3 * count);
    for (std::size_t v = 0; v < nv; ++v)
      if (is_moved(v)) {
        moved.push_back(static_cast<std::uint32_t>(v));
        values.insert(values.end(), {delta[3 * v], delta[3 * v + 1], delta[3 * v + 2]});
      }
  }

  json add_to(Bin& bin, json& views) && {
    if (!dense.empty()) {
      accessor["bufferView"] = bin.add(std::move(dense), views, kArrayBuffer);
    } else if (!moved.empty()) {
      const std::size_t count = moved.size();
      const int iv = bin.add(std::move(moved), views);
      const int vv = bin.add(std::move(values), views);
      accessor["sparse"] = {{"count", count},
                            {"indices", {{"bufferView", iv}, {"componentType", kUint}}},
                            {"values", {{"bufferView", vv}}}};
    }
    return std::move(accessor);
  }
};

// #V unit vertex normals as float xyz: vertex_normals (angle-weighted face normals,
// Thürmer–Wüthrich) in one pass over the faces, sharing each face's cross product between its
// three corner angles (|a × b| is twice the area at every corner). The tests hold it to
// vertex_normals within 1e-6. `sum` is scratch, reused between objects (fresh pages cost more
// than the arithmetic here).
std::vector<float> unit_normals(const std::vector<Vec3>& p, const std::vector<Tri>& triangles, std::vector<Vec3>& sum) {
  sum.assign(p.size(), Vec3::Zero());
  for (const Tri& t : triangles) {
    const Vec3 e01 = p[t[1]] - p[t[0]], e02 = p[t[2]] - p[t[0]], e12 = p[t[2]] - p[t[1]];
    const Vec3 c = e01.cross(e02);
    const double len = c.norm();
    if (!(len > 0.0)) continue;  // degenerate: no normal, as face_normals
    const Vec3 n = c / len;
    const double a0 = std::atan2(len, e01.dot(e02)), a1 = std::atan2(len, -e12.dot(e01));
    sum[t[0]] += a0 * n;
    sum[t[1]] += a1 * n;
    sum[t[2]] += (std::numbers::pi - a0 - a1) * n;  // the angles sum to π: one atan2 fewer
  }
  std::vector<float> out(3 * p.size());
  for (std::size_t v = 0; v < p.size(); ++v) {
    const double len = sum[v].norm();
    // An isolated or degenerate vertex gets +z: glTF wants unit normals.
    const Vec3 u = len > 0.0 ? Vec3(sum[v] / len) : Vec3(0, 0, 1);
    for (int k = 0; k < 3; ++k) out[3 * v + k] = static_cast<float>(u[k]);
  }
  return out;
}

json string_array(const std::vector<std::string>& s) { return json(s); }

// The animated set as glTF binary bytes into `out`; `name` (the file, or "encode_animation_glb")
// starts every message.
void encode(ByteSink& out, const std::string& name, const CompatibleSet& set, const WeightTrack& track,
            const AnimationGlbOptions& options) {
  const int n = set.num_objects();
  if (track.objects != n)
    throw InvalidInput(name + ": the animation is for " + std::to_string(track.objects) + " objects, the set has " +
                       std::to_string(n));
  const std::size_t keys = track.times.size(), m = static_cast<std::size_t>(n - 1);
  if (keys < 2 || track.values.size() != keys * m * (track.interpolation == Interpolation::cubic ? 3 : 1))
    throw InvalidInput(name + ": the weight track has " + std::to_string(keys) + " times and " +
                       std::to_string(track.values.size()) + " values for " + std::to_string(m) + " targets");
  if (track.base < 0 || track.base >= n) throw InvalidInput(name + ": the track's base is out of range");
  const std::size_t nv = static_cast<std::size_t>(set.num_vertices());
  if (nv == 0 || set.triangles.empty()) throw InvalidInput(name + ": glTF cannot hold an empty mesh");
  for (const auto& s : set.shapes)
    if (s.size() != nv) throw InvalidInput(name + ": the set's shapes have different vertex counts");
  std::vector<std::uint32_t> indices(3 * set.triangles.size());
  bool indices_in_range = true;
  for (std::size_t f = 0; f < set.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = set.triangles[f][k];
      indices_in_range &= v >= 0 && static_cast<std::size_t>(v) < nv;
      indices[3 * f + k] = static_cast<std::uint32_t>(v);
    }
  if (!indices_in_range) throw InvalidInput(name + ": triangle index out of range");
  std::vector<std::string> names = set.names;
  names.resize(n);
  for (int i = 0; i < n; ++i)
    if (names[i].empty()) names[i] = i == 0 ? "base" : "target" + std::to_string(i);

  // Per object, in parallel: float32 positions (base) or deltas, and unit normals.
  const auto& B = set.shapes[0];
  std::vector<std::vector<float>> pos(n), nrm(n);
  std::vector<std::string> failure(n);
  tbb::enumerable_thread_specific<std::vector<Vec3>> scratch;
  tbb::parallel_for(0, n, [&](int i) {
    auto& p = pos[i];
    p.resize(3 * nv);
    for (std::size_t v = 0; v < nv; ++v)
      for (int k = 0; k < 3; ++k) {
        const double x = i == 0 ? B[v][k] : set.shapes[i][v][k] - B[v][k];  // deltas in double, rounded once
        p[3 * v + k] = static_cast<float>(x);
        if (!std::isfinite(p[3 * v + k]) && failure[i].empty())
          failure[i] = name + ": vertex " + std::to_string(v) + " of " + names[i] + " is not finite in float32";
      }
    if (options.normals) nrm[i] = unit_normals(set.shapes[i], set.triangles, scratch.local());
  });
  for (const auto& f : failure)
    if (!f.empty()) throw IoError(f);
  scratch.clear();

  // The targets' accessors, in parallel: job 2(i−1) is target i's POSITION, 2(i−1)+1 its NORMAL.
  std::vector<std::optional<DeltaAccessor>> deltas(2 * static_cast<std::size_t>(n - 1));
  tbb::parallel_for(std::size_t{0}, deltas.size(), [&](std::size_t job) {
    const int i = static_cast<int>(job / 2) + 1;
    if (job % 2 == 0) {
      deltas[job].emplace(std::move(pos[i]), options.sparse_targets, true);
    } else if (options.normals) {
      for (std::size_t x = 0; x < 3 * nv; ++x) nrm[i][x] -= nrm[0][x];
      deltas[job].emplace(std::move(nrm[i]), options.sparse_targets, false);
    }
  });

  json views = json::array(), accessors = json::array();
  Bin bin;
  const auto add_accessor = [&](json a) {
    accessors.push_back(std::move(a));
    return static_cast<int>(accessors.size()) - 1;
  };
  json attributes;
  attributes["POSITION"] =
      add_accessor(min_max(pos[0], {{"bufferView", 0}, {"componentType", kFloat}, {"type", "VEC3"}, {"count", nv}}));
  bin.add(std::move(pos[0]), views, kArrayBuffer);  // view 0
  if (options.normals) {
    const int view = bin.add(std::move(nrm[0]), views, kArrayBuffer);
    attributes["NORMAL"] =
        add_accessor({{"bufferView", view}, {"componentType", kFloat}, {"type", "VEC3"}, {"count", nv}});
  }
  const std::size_t index_count = indices.size();
  const int index_view = bin.add(std::move(indices), views, kElementArrayBuffer);
  const int index_accessor =
      add_accessor({{"bufferView", index_view}, {"componentType", kUint}, {"type", "SCALAR"}, {"count", index_count}});
  json targets = json::array();
  for (int i = 1; i < n; ++i) {
    json t;
    t["POSITION"] = add_accessor(std::move(*deltas[2 * (i - 1)]).add_to(bin, views));
    if (options.normals) t["NORMAL"] = add_accessor(std::move(*deltas[2 * (i - 1) + 1]).add_to(bin, views));
    targets.push_back(std::move(t));
  }

  // The animation: input times, output weights.
  std::vector<float> times(track.times.begin(), track.times.end());
  std::vector<float> values(track.values.begin(), track.values.end());
  const std::size_t key_count = times.size(), value_count = values.size();
  const float tmin = times.front(), tmax = times.back();
  const int tv = bin.add(std::move(times), views);
  const int input = add_accessor({{"bufferView", tv},
                                  {"componentType", kFloat},
                                  {"type", "SCALAR"},
                                  {"count", key_count},
                                  {"min", {tmin}},
                                  {"max", {tmax}}});
  const int vv = bin.add(std::move(values), views);
  const int output =
      add_accessor({{"bufferView", vv}, {"componentType", kFloat}, {"type", "SCALAR"}, {"count", value_count}});
  const char* sampler_kind = track.interpolation == Interpolation::step    ? "STEP"
                             : track.interpolation == Interpolation::cubic ? "CUBICSPLINE"
                                                                           : "LINEAR";
  json animation_json = {{"name", options.name},
                         {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}}},
                         {"samplers", {{{"input", input}, {"output", output}, {"interpolation", sampler_kind}}}},
                         {"extras",
                          {{"multimorph",
                            {{"interpolation", to_string(track.key_interpolation)},
                             {"mode", to_string(track.mode)},
                             {"base", names[track.base]},
                             {"resampled", track.resampled},
                             {"fps", track.fps}}}}}};

  const std::vector<double> first = track.first_weights();
  json primitive = {{"attributes", attributes}, {"indices", index_accessor}, {"mode", 4}, {"targets", targets}};
  json gltf = {
      {"asset",
       {{"version", "2.0"},
        {"generator", "multimorph"},
        {"extras", {{"multimorph", {{"version", 1}, {"objects", string_array(names)}}}}}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"name", names[0]}, {"mesh", 0}}}},
      {"meshes",
       {{{"name", names[0]},
         {"primitives", {primitive}},
         {"weights", first},
         {"extras", {{"targetNames", string_array(std::vector<std::string>(names.begin() + 1, names.end()))}}}}}},
      {"accessors", std::move(accessors)},
      {"bufferViews", std::move(views)},
      {"buffers", {{{"byteLength", bin.size()}}}},
      {"animations", {std::move(animation_json)}},
  };
  std::string text = gltf.dump();
  text.resize((text.size() + 3) & ~std::size_t{3}, ' ');
  const std::uint64_t total = 12 + 8 + text.size() + 8 + bin.size();
  if (total > std::numeric_limits<std::uint32_t>::max())
    throw IoError(name + ": the set is too large for one glTF binary (4 GiB)");
  const auto u32 = [](std::uint64_t x) {
    const std::uint32_t v = static_cast<std::uint32_t>(x);
    std::string s(4, '\0');
    std::memcpy(s.data(), &v, 4);  // glTF is little-endian, as every platform we build for
    return s;
  };
  out.reserve(total);
  out.write("glTF" + u32(2) + u32(total));
  out.write(u32(text.size()) + "JSON");
  out.write(text);
  out.write(u32(bin.size()) + "BIN" + std::string(1, '\0'));
  bin.write(out);
}

}  // namespace

std::string encode_animation_glb(const CompatibleSet& set, const WeightTrack& track,
                                 const AnimationGlbOptions& options) {
  StringSink out;
  encode(out, "encode_animation_glb", set, track, options);
  return std::move(out).take();
}

void write_animation_glb(const std::filesystem::path& path, const CompatibleSet& set, const WeightTrack& track,
                         const AnimationGlbOptions& options) {
  AtomicFile file(path);
  encode(file, path.string(), set, track, options);
  file.commit();
}

}  // namespace mm
