// Keyframes and their interpolation.
#include "multimorph/anim/keyframes.h"

#include <algorithm>
#include <cmath>

#include "multimorph/core/errors.h"

namespace mm {

std::string to_string(Interpolation kind) {
  switch (kind) {
    case Interpolation::linear:
      return "linear";
    case Interpolation::step:
      return "step";
    case Interpolation::cubic:
      return "cubic";
  }
  return "linear";
}

Interpolation parse_interpolation(std::string_view name) {
  if (name == "linear") return Interpolation::linear;
  if (name == "step") return Interpolation::step;
  if (name == "cubic") return Interpolation::cubic;
  throw InvalidInput("unknown interpolation '" + std::string(name) + "' (valid: linear, step, cubic)");
}

Animation::Animation(int object_count, AnimationOptions options) : object_count_(object_count) {
  if (object_count < 1)
    throw InvalidInput("an animation needs at least one object, got " + std::to_string(object_count));
  std::vector<std::string> names = std::move(options.names);
  const int base = options.base;
  options_ = std::move(options);
  options_.base = 0;
  std::vector<Inbetween> inbetweens = std::move(options_.inbetweens);
  options_.inbetweens.clear();
  set_base(base);
  set_names(std::move(names));
  set_inbetweens(std::move(inbetweens));
}

void Animation::set_inbetweens(std::vector<Inbetween> inbetweens) {
  check_inbetweens(object_count_, options_.base, inbetweens);
  options_.inbetweens = std::move(inbetweens);
}

void Animation::set_base(int base) {
  if (base < 0 || base >= object_count_)
    throw InvalidInput("base object " + std::to_string(base) + " out of range (" + std::to_string(object_count_) +
                       " objects)");
  options_.base = base;
}

void Animation::set_names(std::vector<std::string> names) {
  if (!names.empty() && static_cast<int>(names.size()) != object_count_)
    throw InvalidInput(std::to_string(names.size()) + " object names for " + std::to_string(object_count_) +
                       " objects");
  options_.names = std::move(names);
}

void Animation::insert(Keyframe key) {
  if (!std::isfinite(key.time) || key.time < 0.0)
    throw InvalidInput("key time " + std::to_string(key.time) + " is not a finite number of seconds ≥ 0");
  if (static_cast<int>(key.weights.size()) != object_count_)
    throw InvalidInput("key at t=" + std::to_string(key.time) + ": " + std::to_string(key.weights.size()) +
                       " weights for " + std::to_string(object_count_) + " objects");
  for (double w : key.weights)
    if (!std::isfinite(w)) throw InvalidInput("key at t=" + std::to_string(key.time) + ": a weight is not finite");
  const auto at =
      std::lower_bound(keys_.begin(), keys_.end(), key.time, [](const Keyframe& k, double t) { return k.time < t; });
  if (at != keys_.end() && at->time == key.time)
    throw InvalidInput("a key at t=" + std::to_string(key.time) + " exists already (key times must be unique)");
  keys_.insert(at, std::move(key));
}

void Animation::add_key(double time, std::span<const double> weights) {
  insert({time, std::vector<double>(weights.begin(), weights.end()), std::nullopt});
}

void Animation::add_point_key(double time, const Vec2& p) {
  auto sw = polygon_weights(object_count_, p, {.coordinates = options_.coordinates});
  insert({time, std::move(sw.weights), p});
}

double Animation::start_time() const {
  if (keys_.empty()) throw InvalidInput("the animation has no keys");
  return keys_.front().time;
}

double Animation::end_time() const {
  if (keys_.empty()) throw InvalidInput("the animation has no keys");
  return keys_.back().time;
}

std::vector<std::vector<double>> Animation::cubic_tangents() const {
  const std::size_t k = keys_.size();
  std::vector<std::vector<double>> m(k, std::vector<double>(object_count_, 0.0));
  if (k < 2) return m;
  for (std::size_t j = 0; j < k; ++j) {
    const std::size_t lo = j == 0 ? 0 : j - 1;
    const std::size_t hi = j + 1 == k ? j : j + 1;
    const double dt = keys_[hi].time - keys_[lo].time;
    for (int i = 0; i < object_count_; ++i) m[j][i] = (keys_[hi].weights[i] - keys_[lo].weights[i]) / dt;
  }
  return m;
}

std::vector<double> Animation::evaluate(double t) const {
  if (keys_.size() < 2)
    throw InvalidInput("an animation needs at least two keys to play, it has " + std::to_string(keys_.size()));
  if (!std::isfinite(t)) throw InvalidInput("animation time is not finite");
  if (t <= keys_.front().time) return keys_.front().weights;
  if (t >= keys_.back().time) return keys_.back().weights;
  // The segment [t_k, t_{k+1}) holding t.
  const auto next =
      std::upper_bound(keys_.begin(), keys_.end(), t, [](double x, const Keyframe& key) { return x < key.time; });
  const std::size_t k = static_cast<std::size_t>(next - keys_.begin()) - 1;
  const Keyframe& a = keys_[k];
  const Keyframe& b = keys_[k + 1];
  if (options_.interpolation == Interpolation::step) return a.weights;
  const double h = b.time - a.time;
  const double s = (t - a.time) / h;
  std::vector<double> w(object_count_);
  if (options_.interpolation == Interpolation::linear) {
    for (int i = 0; i < object_count_; ++i) w[i] = (1.0 - s) * a.weights[i] + s * b.weights[i];
    return w;
  }
  // Hermite basis, glTF's CUBICSPLINE form; tangents only of the keys around the segment.
  const auto tangent = [&](std::size_t j, int i) {
    const std::size_t lo = j == 0 ? 0 : j - 1;
    const std::size_t hi = j + 1 == keys_.size() ? j : j + 1;
    return (keys_[hi].weights[i] - keys_[lo].weights[i]) / (keys_[hi].time - keys_[lo].time);
  };
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  for (int i = 0; i < object_count_; ++i)
    w[i] = h00 * a.weights[i] + h10 * h * tangent(k, i) + h01 * b.weights[i] + h11 * h * tangent(k + 1, i);
  return w;
}

std::vector<double> Animation::coefficients(double t) const {
  return relative_coefficients(evaluate(t), blend_options());
}

}  // namespace mm
