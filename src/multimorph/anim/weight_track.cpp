#include "multimorph/anim/weight_track.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "multimorph/core/errors.h"

namespace mm {
namespace {

// #N coefficients at t before the in-betweens' paths.
std::vector<double> raw_coefficients(const Animation& animation, double t) {
  return coefficients_before_inbetweens(animation.evaluate(t), animation.blend_options());
}

// Whether the coefficient map is affine in the weights: not in average mode with key sums that
// differ (then it divides by a sum that changes with time). `sum` gets the first key's sum.
bool is_affine(const Animation& animation, double& sum) {
  const auto& keys = animation.keys();
  sum = 0.0;
  for (double w : keys[0].weights) sum += w;
  if (animation.options().mode != BlendMode::average || animation.options().interpolation == Interpolation::step)
    return true;
  for (const Keyframe& k : keys) {
    double s = 0.0;
    for (double w : k.weights) s += w;
    if (std::abs(s - sum) > 1e-12 * std::max(1.0, std::abs(sum))) return false;
  }
  return true;
}

// The largest gap between the track's straight lines and the weights at the midpoints of q
// even pieces of [a, b], before the in-betweens' paths (their corners become keys of their own:
// split_at_inbetweens).
double midpoint_error(const Animation& animation, double a, double b, std::size_t q) {
  const int base = animation.blend_options().base;
  const auto at = [&](double t) { return target_weights(raw_coefficients(animation, t), base); };
  double worst = 0.0;
  std::vector<double> left = at(a);
  for (std::size_t i = 0; i < q; ++i) {
    const double t0 = a + (b - a) * static_cast<double>(i) / static_cast<double>(q);
    const double t1 = i + 1 == q ? b : a + (b - a) * static_cast<double>(i + 1) / static_cast<double>(q);
    const std::vector<double> right = at(t1), mid = at(0.5 * (t0 + t1));
    for (std::size_t j = 0; j < mid.size(); ++j) worst = std::max(worst, std::abs(mid[j] - 0.5 * (left[j] + right[j])));
    left = right;
  }
  return worst;
}

// Sample times of the key interval [a, b] after a (b included): the frames of the animation's
// frame grid (t0 + f/fps) inside it, or fewer even samples where those suffice.
void resample_interval(const Animation& animation, double a, double b, double t0, double fps,
                       std::vector<double>& times) {
  const double slack = 1e-3;  // a frame this close to a key (in frames) is the key
  const double first = std::floor((a - t0) * fps + slack) + 1, last = std::ceil((b - t0) * fps - slack) - 1;
  const double frames = std::max(0.0, last - first + 1);
  std::size_t q = 1;
  while (static_cast<double>(q) < frames + 1 && q < kMaxSamplesPerInterval &&
         midpoint_error(animation, a, b, q) > kResampleTolerance)
    q *= 2;
  if (static_cast<double>(q) >= frames + 1) {
    for (double f = first; f <= last; ++f) times.push_back(t0 + f / fps);
  } else {
    for (std::size_t i = 1; i < q; ++i) times.push_back(a + (b - a) * static_cast<double>(i) / static_cast<double>(q));
  }
  times.push_back(b);
}

// A key of the track in relative-form coefficients before the in-betweens' paths: c (#N) and, for
// a cubic track, its derivative per second dc (#N).
struct CoefficientKey {
  double time = 0.0;
  std::vector<double> c, dc;
};

// The cubic Hermite of [a, b] at s in [0, 1]: value (derivative = false) or derivative per second.
double hermite(const CoefficientKey& a, const CoefficientKey& b, std::size_t i, double s, bool derivative) {
  const double h = b.time - a.time, s2 = s * s, s3 = s2 * s;
  if (derivative)
    return ((6 * s2 - 6 * s) * a.c[i] + (3 * s2 - 4 * s + 1) * h * a.dc[i] + (-6 * s2 + 6 * s) * b.c[i] +
            (3 * s2 - 2 * s) * h * b.dc[i]) /
           h;
  return (2 * s3 - 3 * s2 + 1) * a.c[i] + (s3 - 2 * s2 + s) * h * a.dc[i] + (-2 * s3 + 3 * s2) * b.c[i] +
         (s3 - s2) * h * b.dc[i];
}

// Parameters s in (0, 1) where target i's coefficient crosses w on the piece [a, b].
std::vector<double> crossings(const CoefficientKey& a, const CoefficientKey& b, std::size_t i, double w, bool cubic) {
  if (!cubic) {
    const double xa = a.c[i], xb = b.c[i];
    if ((xa < w && w < xb) || (xb < w && w < xa)) return {(w - xa) / (xb - xa)};
    return {};
  }
  // A cubic crosses a level at most three times: bracket on a fine grid, then bisect.
  constexpr int kBrackets = 64;
  std::vector<double> found;
  const auto f = [&](double s) { return hermite(a, b, i, s, false) - w; };
  double s0 = 0.0, f0 = f(0.0);
  for (int k = 1; k <= kBrackets; ++k) {
    const double s1 = static_cast<double>(k) / kBrackets, f1 = f(s1);
    if ((f0 < 0 && f1 > 0) || (f0 > 0 && f1 < 0)) {
      double lo = s0, hi = s1;
      for (int it = 0; it < 80 && hi - lo > 0; ++it) {
        const double mid = 0.5 * (lo + hi);
        ((f(mid) < 0) == (f0 < 0) ? lo : hi) = mid;
      }
      found.push_back(0.5 * (lo + hi));
    }
    s0 = s1;
    f0 = f1;
  }
  return found;
}

// Inserts a key wherever a target's coefficient crosses one of its in-betweens' weights between
// two keys, so that the in-betweens' piecewise-linear paths bend only at keys: between keys the
// morph weights are then affine (cubic) in the coefficients again, and the track is exact.
std::vector<CoefficientKey> split_at_inbetweens(const std::vector<CoefficientKey>& keys,
                                                const std::vector<Inbetween>& inbetweens, bool cubic) {
  std::vector<CoefficientKey> out = {keys.front()};
  for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
    const CoefficientKey &a = keys[k], &b = keys[k + 1];
    std::vector<std::pair<double, const Inbetween*>> at;  // (s, in-between crossed)
    for (const Inbetween& ib : inbetweens)
      for (double s : crossings(a, b, static_cast<std::size_t>(ib.target), ib.weight, cubic)) at.push_back({s, &ib});
    std::sort(at.begin(), at.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& [s, ib] : at) {
      CoefficientKey key;
      key.time = a.time + s * (b.time - a.time);
      // A crossing within float32 of a key (the file's times) is that key; the weights it skips
      // differ by less than float32 resolves.
      if (!(static_cast<float>(key.time) > static_cast<float>(out.back().time) &&
            static_cast<float>(key.time) < static_cast<float>(b.time)))
        continue;
      key.c.resize(a.c.size());
      for (std::size_t i = 0; i < a.c.size(); ++i)
        key.c[i] = cubic ? hermite(a, b, i, s, false) : (1 - s) * a.c[i] + s * b.c[i];
      key.c[static_cast<std::size_t>(ib->target)] = ib->weight;  // on the corner exactly: the in-between itself
      if (cubic) {
        key.dc.resize(a.c.size());
        for (std::size_t i = 0; i < a.c.size(); ++i) key.dc[i] = hermite(a, b, i, s, true);
      }
      out.push_back(std::move(key));
    }
    out.push_back(b);
  }
  return out;
}

}  // namespace

std::vector<double> WeightTrack::first_weights() const {
  const std::size_t m = static_cast<std::size_t>(std::max(objects - 1, 0));
  const std::size_t at = interpolation == Interpolation::cubic ? m : 0;  // after the in-tangent
  if (values.size() < at + m) throw InvalidInput("the weight track has no values");
  return {values.begin() + static_cast<std::ptrdiff_t>(at), values.begin() + static_cast<std::ptrdiff_t>(at + m)};
}

std::vector<double> target_weights(std::span<const double> c, int base) {
  const int n = static_cast<int>(c.size());
  if (base < 0 || base >= n) throw InvalidInput("base " + std::to_string(base) + " out of range");
  std::vector<double> g(n > 0 ? n - 1 : 0);
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    if (i != base) sum += c[i];
  for (int j = 1; j < n; ++j) g[j - 1] = j == base ? 1.0 - sum : c[j];
  return g;
}

WeightTrack weight_track(const Animation& animation, double fps) {
  const int n = animation.object_count();
  if (n < 2) throw InvalidInput("a set of one object has no morph targets to animate");
  if (animation.keys().size() < 2)
    throw InvalidInput("an animation needs at least two keys to play, it has " +
                       std::to_string(animation.keys().size()));
  if (!(fps > 0.0 && fps <= 1000.0)) throw InvalidInput("frame rate " + std::to_string(fps) + " not in (0, 1000]");
  const auto& keys = animation.keys();
  const BlendOptions bo = animation.blend_options();
  if (bo.method == BlendMethod::rigid)
    throw InvalidInput("glTF morph targets play a linear blend; a rigid animation is baked (anim/bake.h)");
  if (!bo.inbetweens.empty() && bo.inbetween_path == InbetweenPath::smooth &&
      animation.options().interpolation != Interpolation::step)
    throw InvalidInput("glTF morph weights cannot follow a smooth in-between path; it is baked (anim/bake.h)");
  WeightTrack track;
  track.objects = n;
  track.interpolation = track.key_interpolation = animation.options().interpolation;
  track.mode = bo.mode;
  track.base = bo.base;
  track.fps = fps;

  double sum0 = 0.0;
  const bool affine = is_affine(animation, sum0);
  if (affine) {
    for (const Keyframe& k : keys) track.times.push_back(k.time);
  } else {
    track.resampled = true;
    track.interpolation = Interpolation::linear;
    track.times.push_back(keys.front().time);
    for (std::size_t k = 0; k + 1 < keys.size(); ++k)
      resample_interval(animation, keys[k].time, keys[k + 1].time, keys.front().time, fps, track.times);
  }
  for (std::size_t k = 1; k < track.times.size(); ++k)
    if (!(static_cast<float>(track.times[k]) > static_cast<float>(track.times[k - 1])))
      throw InvalidInput("key times " + std::to_string(track.times[k - 1]) + " and " + std::to_string(track.times[k]) +
                         " are the same time in glTF (float32)");

  // The keys in coefficients before the in-betweens (cubic: with their derivatives), then a key
  // at every corner of an in-between's path, then each mapped to morph weights.
  std::vector<CoefficientKey> raw(track.times.size());
  for (std::size_t k = 0; k < raw.size(); ++k) {
    raw[k].time = track.times[k];
    raw[k].c = affine ? coefficients_before_inbetweens(keys[k].weights, bo) : raw_coefficients(animation, raw[k].time);
  }
  const bool cubic = track.interpolation == Interpolation::cubic;
  if (cubic) {  // affine: the coefficients' derivatives are the tangents mapped by the linear part
    const auto tangents = animation.cubic_tangents();
    for (std::size_t k = 0; k < raw.size(); ++k) {
      raw[k].dc.assign(n, 0.0);
      if (bo.mode == BlendMode::relative) {
        for (int i = 0; i < n; ++i) raw[k].dc[i] = i == bo.base ? 0.0 : tangents[k][i];
      } else if (bo.mode == BlendMode::average) {
        for (int i = 0; i < n; ++i) raw[k].dc[i] = tangents[k][i] / sum0;
      }  // mean: constant
    }
  }
  if (!bo.inbetweens.empty() && track.interpolation != Interpolation::step) {
    const std::size_t before = raw.size();
    raw = split_at_inbetweens(raw, bo.inbetweens, cubic);
    track.inbetween_keys = raw.size() - before;
    track.times.clear();
    for (const CoefficientKey& key : raw) track.times.push_back(key.time);
  }

  const auto push = [&](const std::vector<double>& g) { track.values.insert(track.values.end(), g.begin(), g.end()); };
  const auto path = [&](const std::vector<double>& c) {
    return bo.inbetweens.empty() ? c : apply_inbetweens(c, bo.base, bo.inbetweens, bo.inbetween_path);
  };
  const std::vector<double> g0 = target_weights(std::vector<double>(n, 0.0), bo.base);
  const auto tangent = [&](const CoefficientKey& key, int side) {  // linear part of target_weights ∘ path
    std::vector<double> dg = target_weights(
        bo.inbetweens.empty() ? key.dc : apply_inbetweens_slope(key.c, key.dc, bo.base, bo.inbetweens, side), bo.base);
    for (std::size_t j = 0; j < dg.size(); ++j) dg[j] -= g0[j];
    return dg;
  };
  for (const CoefficientKey& key : raw) {
    if (cubic) push(tangent(key, -1));  // glTF's order: in-tangent, value, out-tangent
    push(target_weights(path(key.c), bo.base));
    if (cubic) push(tangent(key, +1));
  }
  return track;
}

}  // namespace mm
