#include "multimorph/anim/weight_track.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "multimorph/core/errors.h"

namespace mm {
namespace {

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
// even pieces of [a, b].
double midpoint_error(const Animation& animation, double a, double b, std::size_t q) {
  const int base = animation.blend_options().base;
  const auto at = [&](double t) { return target_weights(animation.coefficients(t), base); };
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

  const auto push = [&](const std::vector<double>& g) { track.values.insert(track.values.end(), g.begin(), g.end()); };
  if (track.interpolation != Interpolation::cubic) {
    if (affine) {
      for (const Keyframe& k : keys) push(target_weights(relative_coefficients(k.weights, bo), bo.base));
    } else {
      for (double t : track.times) push(target_weights(animation.coefficients(t), bo.base));
    }
    return track;
  }
  // Cubic and affine: values map by the affine map, tangents by its linear part.
  const auto tangents = animation.cubic_tangents();
  const std::vector<double> zero(n, 0.0);
  const std::vector<double> g0 = target_weights(zero, bo.base);
  for (std::size_t k = 0; k < keys.size(); ++k) {
    std::vector<double> dc(n, 0.0);  // the coefficients' derivative
    if (bo.mode == BlendMode::relative) {
      for (int i = 0; i < n; ++i) dc[i] = i == bo.base ? 0.0 : tangents[k][i];
    } else if (bo.mode == BlendMode::average) {
      for (int i = 0; i < n; ++i) dc[i] = tangents[k][i] / sum0;
    }  // mean: constant
    std::vector<double> dg = target_weights(dc, bo.base);
    for (std::size_t j = 0; j < dg.size(); ++j) dg[j] -= g0[j];
    push(dg);
    push(target_weights(relative_coefficients(keys[k].weights, bo), bo.base));
    push(dg);
  }
  return track;
}

}  // namespace mm
