#pragma once
//! Keyframe animation of a compatible set (REFERENCE §6): keys (time, weight vector), weights
//! between keys by linear (the thesis), step or cubic interpolation, interpreted by a blend mode.
//!
//! Cubic interpolation is a C1 Catmull-Rom spline in Hermite form: on [t_k, t_{k+1}] with
//! s = (t − t_k)/h, h = t_{k+1} − t_k,
//!   w(t) = (2s³ − 3s² + 1) w_k + (s³ − 2s² + s) h m_k + (−2s³ + 3s²) w_{k+1} + (s³ − s²) h m_{k+1},
//! the tangent (per second) m_k = (w_{k+1} − w_{k−1}) / (t_{k+1} − t_{k−1}) at an inner key and the
//! one-sided slope at the first and last key (two keys: a straight line). This is glTF's
//! CUBICSPLINE with in- and out-tangent m_k, so an export reproduces it exactly.
//! Overshoot: the spline passes through every key but may leave the range of two neighbouring
//! keys (keys 0, 0, 1, 1 rise above 1 before the last key); weights are not clamped (that would
//! break C1 and the exact export), and in average mode Σw may then cross 0 (an error there).
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "multimorph/blend/blend.h"
#include "multimorph/blend/weights.h"

namespace mm {

enum class Interpolation {
  linear,  //!< the thesis: straight lines between keys
  step,    //!< a key's weights hold until the next key
  cubic,   //!< Catmull-Rom (see the file comment)
};
[[nodiscard]] std::string to_string(Interpolation kind);  //!< "linear", "step", "cubic"
//! \throw InvalidInput for another name (the message lists the valid ones).
[[nodiscard]] Interpolation parse_interpolation(std::string_view name);

struct Keyframe {
  double time = 0.0;            //!< seconds, ≥ 0
  std::vector<double> weights;  //!< #N, finite (one per object; the base's is ignored in relative mode)
  //! The point of the 2D morphing space the weights were computed from (polygon_weights), if
  //! any: kept so that a settings file writes the key back as it was given.
  std::optional<Vec2> point;
};

//! The animation settings: what a settings file holds and what applies to any compatible set
//! with `object_count` objects.
struct AnimationOptions {
  Interpolation interpolation = Interpolation::linear;
  BlendMode mode = BlendMode::relative;
  int base = 0;                                                     //!< base object (relative mode)
  PolygonCoordinates coordinates = PolygonCoordinates::wachspress;  //!< for keys given as points
  std::vector<std::string> names = {};                              //!< empty, or #N object names (informational)
  BlendMethod method = BlendMethod::linear;                         //!< how each frame blends (rigid: rigid_blend.h)
  std::vector<Inbetween> inbetweens = {};                           //!< in-between targets (blend.h)
  InbetweenPath inbetween_path = InbetweenPath::linear;             //!< the path through them (blend.h)
};

//! Keys sorted by time, unique times. Evaluation needs at least two keys.
class Animation {
 public:
  //! \throw InvalidInput for object_count < 1, a base out of range, names of the wrong count.
  explicit Animation(int object_count, AnimationOptions options = {});

  //! Adds a key. \throw InvalidInput when a key at `time` exists already (exactly equal), time
  //! is negative or not finite, weights are not #N finite numbers.
  void add_key(double time, std::span<const double> weights);
  //! Adds a key with the weights of point p of the 2D morphing space of N objects
  //! (polygon_weights with options().coordinates). \throw InvalidInput as add_key and
  //! polygon_weights (N < 2, p outside).
  void add_point_key(double time, const Vec2& p);

  //! #N weights at time t: clamped to the first / last key outside the key range.
  //! \throw InvalidInput with fewer than two keys, or t not finite.
  [[nodiscard]] std::vector<double> evaluate(double t) const;
  //! #N relative-form coefficients at t (relative_coefficients of evaluate(t) by mode and base).
  //! \throw InvalidInput as evaluate, or where the mode divides by Σw = 0.
  [[nodiscard]] std::vector<double> coefficients(double t) const;
  //! Blend options of this animation (mode, base, method).
  [[nodiscard]] BlendOptions blend_options() const {
    BlendOptions o;
    o.mode = options_.mode;
    o.base = options_.base;
    o.method = options_.method;
    o.inbetweens = options_.inbetweens;
    o.inbetween_path = options_.inbetween_path;
    return o;
  }

  //! Per-second tangents m_k of the cubic spline (#keys × #N), as in the file comment.
  [[nodiscard]] std::vector<std::vector<double>> cubic_tangents() const;

  [[nodiscard]] const std::vector<Keyframe>& keys() const { return keys_; }
  [[nodiscard]] int object_count() const { return object_count_; }
  [[nodiscard]] const AnimationOptions& options() const { return options_; }
  [[nodiscard]] double start_time() const;  //!< \throw InvalidInput without keys
  [[nodiscard]] double end_time() const;    //!< \throw InvalidInput without keys

  //! Changes interpolation or mode (always valid). For base and names see the constructor.
  void set_interpolation(Interpolation kind) { options_.interpolation = kind; }
  void set_mode(BlendMode mode) { options_.mode = mode; }
  void set_method(BlendMethod method) { options_.method = method; }
  void set_inbetween_path(InbetweenPath path) { options_.inbetween_path = path; }
  //! \throw InvalidInput as apply_inbetweens for in-betweens that do not fit this animation's objects and base.
  void set_inbetweens(std::vector<Inbetween> inbetweens);
  //! \throw InvalidInput for a base out of range.
  void set_base(int base);
  //! \throw InvalidInput for names that are not empty and not #N.
  void set_names(std::vector<std::string> names);

 private:
  void insert(Keyframe key);
  int object_count_ = 0;
  AnimationOptions options_;
  std::vector<Keyframe> keys_;
};

}  // namespace mm
