#pragma once
//! Rotation-aware multi-way blending (REFERENCE §13; Alexa 2002, Sumner et al. 2005, Xu et al.
//! 2005): per triangle, each object's deformation gradient relative to the base, split by polar
//! decomposition into a rotation R_i and a stretch S_i; the blend's coefficients c_i (the same as
//! the linear blend's, relative_coefficients) give R(w) = exp(Σ c_i log R_i) and
//! S(w) = I + Σ c_i (S_i − I); the positions are the least-squares fit of every triangle's
//! gradient to R(w) S(w) (a Poisson system on the set's connectivity with the base's cotangent
//! weights, factored once), translated so that their centroid is the linear blend's. A shape and
//! its copy turned by θ meet half way as the shape turned by θ/2, not squashed to cos²(θ/2) of
//! its volume.
#include <memory>
#include <span>
#include <vector>

#include "multimorph/blend/blend.h"
#include "multimorph/core/compatible_set.h"

namespace mm {

//! A set prepared for rotation-aware blending relative to one base object: the rotations'
//! logarithms (their angles chosen to agree across neighbouring triangles, so turns past 180° and
//! twisted limbs stay whole) and stretches of every object, and the factored Poisson system.
//! Each blend is then a pass over the triangles and one back-substitution. Callable from several
//! threads at once.
class RigidBlender {
 public:
  //! \throw InvalidInput for a base out of range or an empty set; SolverError when the base's
  //! system cannot be factored (a base with collapsed triangles everywhere).
  explicit RigidBlender(const CompatibleSet& set, int base = 0);
  ~RigidBlender();
  RigidBlender(RigidBlender&&) noexcept;
  RigidBlender& operator=(RigidBlender&&) noexcept;

  //! #V blended positions for #N weights read as `options` says (its base must be this
  //! blender's). One-hot weights reproduce that object up to the solve's round-off.
  //! \throw InvalidInput as relative_coefficients, for another base, or for masks (linear only).
  [[nodiscard]] std::vector<Vec3> positions(std::span<const double> weights, const BlendOptions& options = {}) const;
  //! The same for relative-form coefficients (#N, the base's entry ignored; relative_coefficients).
  //! \throw InvalidInput for a wrong count or a coefficient that is not finite.
  [[nodiscard]] std::vector<Vec3> positions_for_coefficients(std::span<const double> coefficients) const;

  [[nodiscard]] int base() const;
  [[nodiscard]] int num_objects() const;
  [[nodiscard]] int num_vertices() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mm
