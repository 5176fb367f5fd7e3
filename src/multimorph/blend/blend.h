#pragma once
//! Weight interpretation (REFERENCE §5): relative to a base (eq. 5.2.1), weighted average
//! (eq. 8.2.1) and plain mean, exact in double (blend; the fast float32 engine is blender.h), with
//! optional per-target vertex masks (masks.h makes them).
//!
//! Every mode is an affine combination of the objects, so every mode is evaluated in the relative
//! form M = B + Σ_{i≠b} c_i (T_i − B) with coefficients c from relative_coefficients(); masks
//! scale a target's coefficient per vertex: M(v) = B(v) + Σ_{i≠b} c_i m_i(v) (T_i(v) − B(v)).
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "multimorph/core/compatible_set.h"
#include "multimorph/core/tri_mesh.h"

namespace mm {

enum class BlendMode {
  relative,  //!< eq. 5.2.1: M = B + Σ_{i≠b} w_i (T_i − B); the base's own weight is ignored
  average,   //!< eq. 8.2.1: M = Σ w_i T_i / Σ w_i; Σ w = 0 is an error
  mean,      //!< M = (1/n) Σ T_i; weights ignored
};
[[nodiscard]] std::string to_string(BlendMode mode);  //!< "relative", "average", "mean"
//! \throw InvalidInput for another name.
[[nodiscard]] BlendMode parse_blend_mode(std::string_view name);

//! How a vertex travels between the objects.
enum class BlendMethod {
  linear,  //!< the thesis's: along the straight line of the relative form (every blend-shape system)
  rigid,   //!< rotation-aware (rigid_blend.h): each triangle's rotation blended, then a Poisson solve
};
[[nodiscard]] std::string to_string(BlendMethod method);  //!< "linear", "rigid"
//! \throw InvalidInput for another name.
[[nodiscard]] BlendMethod parse_blend_method(std::string_view name);

//! An in-between target (3ds Max's progressive morph, Maya's in-betweens, USD's inbetween shapes):
//! object `object` of the set is target `target`'s shape at weight `weight` in (0, 1). A target's
//! delta then follows the piecewise-linear path through its in-betweens (apply_inbetweens); the
//! in-between object takes no weight of its own.
struct Inbetween {
  int target = 0;
  int object = 0;
  double weight = 0.5;
};

//! The path a target's delta follows through its in-betweens, D_0 = 0 (the base) at weight 0, the
//! in-betweens' deltas D_j at their weights w_j, the target's own D at 1.
enum class InbetweenPath {
  linear,  //!< straight segments between consecutive D_j (3ds Max's tension 0, Maya, USD)
  //! A C1 cubic through every D_j at its w_j: Catmull-Rom with the weights as its knots (Barry &
  //! Goldman's non-uniform form), tangent m_j = (h_j s_{j−1} + h_{j−1} s_j) / (h_{j−1} + h_j) at an
  //! in-between (s_j the chord slopes, h_j = w_{j+1} − w_j: the slope at w_j of the parabola through
  //! the three nodes around it), at 0 and 1 the slope of the parabola through the three end nodes;
  //! Hermite between nodes. With one in-between it is that parabola; with none the straight line.
  //! Below 0 and above 1 it extends along its end tangents. (Centripetal knots would put an
  //! in-between at another weight than its own.)
  smooth,
};
[[nodiscard]] std::string to_string(InbetweenPath path);  //!< "linear", "smooth"
//! \throw InvalidInput for another name.
[[nodiscard]] InbetweenPath parse_inbetween_path(std::string_view name);

struct BlendOptions {
  BlendMode mode = BlendMode::relative;
  int base = 0;  //!< index of the base object b (relative mode; the other modes need none, but
                 //!< masks are relative to it in every mode)
  //! Relative mode only — the thesis's checkbox "the base's weight counts": the base's weight
  //! w_b enters like the others and the weights are normalized over all objects,
  //! c_i = w_i / Σ_j w_j (i ≠ b). With weights summing to 1 (a point of a morphing space) this is
  //! plain relative mode; with independent weights the base's slider holds the shape back
  //! (base 1, target 1 → half way). It equals eq. 8.2.1; Σ w = 0 is an error.
  bool base_weight_counts = false;
  //! Empty (no masks), or #N entries: entry i empty (no mask) or #V values in [0, 1] that scale
  //! target i per vertex (see vertex_mask()). The base's entry must be empty.
  std::vector<std::vector<double>> masks;
  //! linear, or rigid (no masks; the coefficients are the same, applied to rotations and stretches).
  BlendMethod method = BlendMethod::linear;
  //! In-between targets (any number per target); applied to the coefficients (apply_inbetweens).
  std::vector<Inbetween> inbetweens;
  //! The path through them: straight segments or a smooth curve (InbetweenPath).
  InbetweenPath inbetween_path = InbetweenPath::linear;
};

//! #N coefficients c of the relative form (c_b = 0) for `weights` (#N, finite).
//! relative: c_i = w_i; base_weight_counts: c_i = w_i / Σ w; average: c_i = w_i / Σ w; mean: 1/N
//! (N without the in-between objects). Then the in-betweens' paths (apply_inbetweens).
//! \throw InvalidInput for a wrong count, a non-finite weight, a base out of range, Σ w = 0
//! where the mode divides by it; bad in-betweens, or a weight on an in-between object.
[[nodiscard]] std::vector<double> relative_coefficients(std::span<const double> weights,
                                                        const BlendOptions& options = {});
//! relative_coefficients before the in-betweens' paths (in-between objects 0, each target's
//! coefficient as its weight gives it): relative_coefficients = apply_inbetweens of it.
//! \throw InvalidInput as relative_coefficients, less the in-betweens' checks.
[[nodiscard]] std::vector<double> coefficients_before_inbetweens(std::span<const double> weights,
                                                                 const BlendOptions& options = {});

//! The in-between paths on relative-form coefficients c (#N, c_b = 0): for a target T with
//! in-betweens I_1..I_m at weights 0 < w_1 < ... < w_m < 1 (w_0 = 0 the base, w_{m+1} = 1 T itself),
//! its delta at c_T = x follows `path`. linear: at x in [w_j, w_{j+1}],
//! D(x) = D_j + (x − w_j)/(w_{j+1} − w_j) (D_{j+1} − D_j), D_0 = 0: the coefficient x moves to the
//! segment's two ends, (1 − t) on I_j and t on I_{j+1}; below 0 and above 1 the first and last
//! segments extend. smooth: the Hermite's four basis values on the segment's ends and the nodes
//! their tangents are made of (InbetweenPath::smooth). At x = w_j exactly, 1 on I_j and 0 elsewhere
//! either way. Linear in the deltas, so every blend (linear, rigid, an animation) follows the path.
//! \throw InvalidInput as check_inbetweens, or for an in-between object with a coefficient of its own.
[[nodiscard]] std::vector<double> apply_inbetweens(std::vector<double> c, int base,
                                                   const std::vector<Inbetween>& inbetweens,
                                                   InbetweenPath path = InbetweenPath::linear);
//! The one-sided derivative of apply_inbetweens at c along dc (#N each, dc of an in-between object
//! 0): a linear path is piecewise linear, so where a target's coefficient is exactly an in-between's
//! weight, the slope of the segment it comes from (side < 0: c − ε dc) or goes to (side > 0: c + ε dc);
//! a smooth path is C1 and both sides agree.
//! \throw InvalidInput as apply_inbetweens, or for dc of another size or on an in-between object.
[[nodiscard]] std::vector<double> apply_inbetweens_slope(std::span<const double> c, std::span<const double> dc,
                                                         int base, const std::vector<Inbetween>& inbetweens, int side,
                                                         InbetweenPath path = InbetweenPath::linear);

//! Whether `inbetweens` fit a set of `objects` objects with base `base`, before any weights.
//! \throw InvalidInput (naming the objects by index) for a target or object out of range or the
//! base, an object that is its own target, an in-between twice or of two targets, a target that is an
//! in-between, a weight outside (0, 1) or twice on one target.
void check_inbetweens(int objects, int base, const std::vector<Inbetween>& inbetweens);

//! The blended positions, in double: each vertex as Σ_i a_i T_i with a_b = 1 − Σ_{i≠b} a_i, so a
//! weight of 1 on one target (the others 0) reproduces it bit for bit and all weights 0 give the
//! base bit for bit. #V positions.
//! \throw InvalidInput as relative_coefficients, or for masks of the wrong size or on the base.
[[nodiscard]] std::vector<Vec3> blend_positions(const CompatibleSet& set, std::span<const double> weights,
                                                const BlendOptions& options = {});
//! blend_positions with the set's triangles.
[[nodiscard]] TriMesh blend(const CompatibleSet& set, std::span<const double> weights,
                            const BlendOptions& options = {});

class RigidBlender;

//! blend() of one set for many weight vectors (animation frames), in double: the rigid method's
//! preparation (rotations, factorization) is done once here. Keeps a reference to `set`.
class PreparedBlend {
 public:
  //! \throw as blend for the options (a base out of range, masks that do not fit).
  PreparedBlend(const CompatibleSet& set, const BlendOptions& options);
  [[nodiscard]] std::vector<Vec3> positions(std::span<const double> weights) const;
  [[nodiscard]] TriMesh mesh(std::span<const double> weights) const;

 private:
  const CompatibleSet& set_;
  BlendOptions options_;
  std::shared_ptr<const RigidBlender> rigid_;  // method rigid only
};

}  // namespace mm
