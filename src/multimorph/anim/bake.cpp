// Sampling a curved animation path into glTF's straight lines (bake.h).
#include "multimorph/anim/bake.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <queue>
#include <string>

#include "multimorph/core/errors.h"

namespace mm {
namespace {

using Shape = std::vector<Vec3>;

// The true path's shapes, each time computed once (the probes of a piece are its halves' midpoints).
class PathSampler {
 public:
  PathSampler(const CompatibleSet& set, const Animation& animation)
      : animation_(animation), blend_(set, animation.blend_options()) {}

  const Shape& at(double t) {
    auto it = shapes_.find(t);
    if (it == shapes_.end()) it = shapes_.emplace(t, blend_.positions(animation_.evaluate(t))).first;
    return it->second;
  }

  // The largest vertex distance at t between the true shape and the cross-fade of [a, b].
  double distance(double a, double b, double t) {
    const Shape &x = at(t), &p = at(a), &q = at(b);
    const double s = (t - a) / (b - a);
    double worst = 0.0;
    for (std::size_t v = 0; v < x.size(); ++v)
      worst = std::max(worst, (x[v] - ((1 - s) * p[v] + s * q[v])).squaredNorm());
    return std::sqrt(worst);
  }

 private:
  const Animation& animation_;
  PreparedBlend blend_;
  std::map<double, Shape> shapes_;
};

// Whether t lies strictly between a and b in float32 (glTF's times).
bool between_in_float(double a, double t, double b) {
  return static_cast<float>(a) < static_cast<float>(t) && static_cast<float>(t) < static_cast<float>(b);
}

struct Piece {
  double a = 0.0, b = 0.0, error = 0.0;
  bool operator<(const Piece& o) const { return error < o.error; }
};

// A piece's error: the largest distance at its quarter, half and three-quarter times (the
// midpoints of its halves, so that a halved piece's probes are computed already).
Piece probe(PathSampler& path, double a, double b) {
  const double m = 0.5 * (a + b);
  return {a, b,
          std::max({path.distance(a, b, 0.5 * (a + m)), path.distance(a, b, m), path.distance(a, b, 0.5 * (m + b))})};
}

// Adaptive samples: the keys, then the worst piece halved while it is beyond `tolerance` (absolute).
std::vector<double> adaptive_samples(PathSampler& path, const std::vector<double>& keys, double tolerance,
                                     std::size_t max_samples, bool& capped) {
  std::vector<double> samples = keys;
  std::priority_queue<Piece> pieces;
  for (std::size_t k = 0; k + 1 < keys.size(); ++k) pieces.push(probe(path, keys[k], keys[k + 1]));
  while (!pieces.empty() && pieces.top().error > tolerance) {
    const Piece p = pieces.top();
    pieces.pop();
    const double m = 0.5 * (p.a + p.b);
    if (!between_in_float(p.a, m, p.b)) continue;  // as fine as glTF's times go
    if (samples.size() >= max_samples) {
      capped = true;
      break;
    }
    samples.push_back(m);
    pieces.push(probe(path, p.a, m));
    pieces.push(probe(path, m, p.b));
  }
  std::sort(samples.begin(), samples.end());
  return samples;
}

std::vector<double> uniform_samples(const std::vector<double>& keys, int per_interval) {
  std::vector<double> samples = {keys.front()};
  for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
    for (int i = 1; i < per_interval; ++i)
      samples.push_back(keys[k] + (keys[k + 1] - keys[k]) * static_cast<double>(i) / per_interval);
    samples.push_back(keys[k + 1]);
  }
  for (std::size_t j = 1; j < samples.size(); ++j)
    if (!(static_cast<float>(samples[j - 1]) < static_cast<float>(samples[j])))
      throw InvalidInput("bake: samples at " + std::to_string(samples[j - 1]) + " s and " + std::to_string(samples[j]) +
                         " s are the same time in glTF (float32): fewer samples per key interval");
  return samples;
}

// The check: every piece at its eighths (binary midpoints, so the probes' shapes serve again).
void check(PathSampler& path, const std::vector<double>& samples, BakeReport& report) {
  for (std::size_t j = 0; j + 1 < samples.size(); ++j) {
    const double a = samples[j], b = samples[j + 1];
    std::vector<double> times = {a, b};
    for (int depth = 0; depth < 3; ++depth) {
      std::vector<double> finer;
      for (std::size_t i = 0; i + 1 < times.size(); ++i)
        finer.insert(finer.end(), {times[i], 0.5 * (times[i] + times[i + 1])});
      finer.push_back(b);
      times = std::move(finer);
    }
    for (std::size_t i = 1; i + 1 < times.size(); ++i) {
      const double d = path.distance(a, b, times[i]);
      ++report.checked;
      if (d > report.distance) {
        report.distance = d;
        report.distance_time = times[i];
      }
    }
  }
}

std::vector<double> key_times(const Animation& animation) {
  std::vector<double> times;
  for (const Keyframe& k : animation.keys()) times.push_back(k.time);
  return times;
}

void check_options(const BakeOptions& o) {
  if (o.samples_per_interval < 0)
    throw InvalidInput("bake: " + std::to_string(o.samples_per_interval) + " samples per key interval (at least 1)");
  if (!(o.tolerance > 0 && std::isfinite(o.tolerance)))
    throw InvalidInput("bake: the tolerance " + std::to_string(o.tolerance) +
                       " is not a positive fraction of the diagonal");
  if (o.max_samples < 2) throw InvalidInput("bake: at most " + std::to_string(o.max_samples) + " samples (at least 2)");
}

// The rigid bake's objects: the base's own geometry, then one object per sample.
CompatibleSet sample_set(const CompatibleSet& set, int base, PathSampler& path, const std::vector<double>& samples) {
  CompatibleSet out;
  out.triangles = set.triangles;
  std::vector<std::string> names = {set.names[base]};
  out.shapes.push_back(set.shapes[base]);
  const int digits = std::max(4, static_cast<int>(std::to_string(samples.size() - 1).size()));
  for (std::size_t j = 0; j < samples.size(); ++j) {
    const std::string index = std::to_string(j);
    names.push_back("rigid_" + std::string(digits - index.size(), '0') + index);
    out.shapes.push_back(path.at(samples[j]));
  }
  out.names = unique_names(names);
  return out;
}

}  // namespace

bool needs_bake(const Animation& animation) {
  const AnimationOptions& o = animation.options();
  if (o.method == BlendMethod::rigid) return true;
  return !o.inbetweens.empty() && o.inbetween_path == InbetweenPath::smooth && o.interpolation != Interpolation::step;
}

GltfAnimation gltf_animation(const CompatibleSet& set, const Animation& animation,
                             const GltfAnimationOptions& options) {
  const BakeOptions& bo = options.bake;
  check_options(bo);
  GltfAnimation out;
  if (!needs_bake(animation)) {
    if (bo.samples_per_interval != 0)
      throw InvalidInput(
          "bake: this animation plays exactly in glTF (linear method, straight in-between paths); a bake applies to "
          "the rigid method or a smooth in-between path");
    out.track = weight_track(animation, options.fps);
    return out;
  }
  if (animation.keys().size() < 2)
    throw InvalidInput("an animation needs at least two keys to play, it has " +
                       std::to_string(animation.keys().size()));
  if (animation.object_count() != set.num_objects())
    throw InvalidInput("bake: the animation is for " + std::to_string(animation.object_count()) +
                       " objects, the set has " + std::to_string(set.num_objects()));
  const bool step = animation.options().interpolation == Interpolation::step;
  if (step && bo.samples_per_interval != 0)
    throw InvalidInput("bake: a step animation holds each key's shape until the next key; it is baked at its keys");
  const std::vector<double> keys = key_times(animation);
  if (bo.samples_per_interval != 0 &&
      static_cast<double>(bo.samples_per_interval) * static_cast<double>(keys.size() - 1) + 1 >
          static_cast<double>(bo.max_samples))
    throw InvalidInput("bake: " + std::to_string(bo.samples_per_interval) + " samples per key interval × " +
                       std::to_string(keys.size() - 1) + " intervals is more than " + std::to_string(bo.max_samples) +
                       " samples");

  const BlendOptions blend = animation.blend_options();
  PathSampler path(set, animation);
  BakeReport report;
  report.diagonal = bounding_box(set.mesh(blend.base)).diagonal();
  report.adaptive = !step && bo.samples_per_interval == 0;
  report.tolerance = bo.tolerance;
  std::vector<double> samples;
  if (step)
    samples = keys;
  else if (report.adaptive)
    samples = adaptive_samples(path, keys, bo.tolerance * report.diagonal, bo.max_samples, report.capped);
  else
    samples = uniform_samples(keys, bo.samples_per_interval);
  report.samples = samples.size();
  if (!step) check(path, samples, report);
  if (report.diagonal > 0) report.distance /= report.diagonal;

  WeightTrack& track = out.track;
  track.interpolation = step ? Interpolation::step : Interpolation::linear;
  track.key_interpolation = animation.options().interpolation;
  track.resampled = true;
  track.fps = options.fps;
  track.times = samples;
  if (blend.method == BlendMethod::rigid) {
    // Sample j is morph target j: weight 1 at its own time, cross-faded with its neighbours between.
    out.set = sample_set(set, blend.base, path, samples);
    const std::size_t m = samples.size();
    track.objects = static_cast<int>(m + 1);
    track.values.assign(m * m, 0.0);
    for (std::size_t j = 0; j < m; ++j) track.values[j * m + j] = 1.0;
  } else {
    // A linear blend: the samples' weight vectors, interpolated by glTF as their shapes would be.
    track.objects = set.num_objects();
    track.mode = blend.mode;
    track.base = blend.base;
    for (double t : samples) {
      const std::vector<double> g = target_weights(relative_coefficients(animation.evaluate(t), blend), blend.base);
      track.values.insert(track.values.end(), g.begin(), g.end());
    }
  }
  out.bake = report;
  return out;
}

}  // namespace mm
