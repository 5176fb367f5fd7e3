#pragma once
//! Spherical parametrization (REFERENCE §2 step 1): one unit vector per vertex of a closed genus-0
//! mesh such that the triangles tile the unit sphere exactly once.
//!
//! Convention: a map is *bijective* when every triangle (a, b, c), counter-clockwise as stored, has
//! det[u_a, u_b, u_c] > 0 (decided exactly) and the signed spherical areas sum to 4π. Every map
//! returned here passes that check; it is made after every computation.
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "multimorph/core/progress.h"
#include "multimorph/core/tri_mesh.h"

namespace mm {

enum class SphereMapMethod {
  //! Progressive (area-balanced) when `area_balance`, else Conformal.
  Auto,
  //! Cotangent weights (negative ones clamped positive), one vertex punctured and its link put on
  //! a circle spaced by its angles, inverse stereographic projection, then Choi-Lam-Lui's fix-up of
  //! the half around the puncture and Möbius centering. Angle-preserving; area distortion grows
  //! exponentially along elongated parts (hose: areas down to 1e-14). Falls back to Progressive
  //! when any triangle flips or degenerates in double precision.
  Conformal,
  //! Tutte embedding (uniform weights, punctured vertex's link on a regular polygon), inverse
  //! stereographic projection at a scale that makes every chord triangle positive, Möbius centering.
  //! Bijective in exact arithmetic; falls back to Progressive when rounding flips a triangle.
  Tutte,
  //! Coarse to fine (Praun & Hoppe 2003 style): half-edge collapses down to a tetrahedron, then
  //! vertex splits in reverse, each split placed inside its sector and every move checked exactly,
  //! minimizing the distortion energy (see StretchEnergy) at every level. Bijective by
  //! construction and low in area distortion, also on long thin parts.
  Progressive,
};

//! The distortion energy that the area-balancing step minimizes, per surface triangle of area A
//! with J its linear map to the chord triangle on the sphere (σ1, σ2 its singular values; reference
//! areas scaled to the sphere's). Both are barriers: infinite as a triangle approaches a flip.
enum class StretchEnergy {
  //! A (α (σ1/σ2 + σ2/σ1) + 1/det J): equal areas first (Σ det J is fixed by the sphere's area,
  //! so Σ A/det J is least when every det J is 1), angles weighted by α (an AMIPS-style energy).
  //! Measured at α = 0.1: mean |log area ratio| <= 0.36 on every closed genus-0 animal and human
  //! of CGAL's data (man 0.35, dino 0.34, camel 0.26), mean quasi-conformal ratio 2-9.
  AreaAndAngle,
  //! A (α ‖J‖² + ‖J⁻¹‖²): symmetric Dirichlet for α = 1 (isometric distortion, close to Praun &
  //! Hoppe's L2 stretch). Better angles (mean quasi-conformal ratio 6-7 where AreaAndAngle gives
  //! 8-9), about 1.7-2x its area distortion on elongated shapes (α = 1: man 0.59, dino 0.66).
  SymmetricDirichlet,
};

//! Target directions for a map (registration, correspond/registration.h): the map's energy gets a
//! data term Σ_v w_v |u_v - t_v|², scaled so that a weighted mean squared chord error m costs
//! `strength` x m times the distortion energy's lower bound. The map stays bijective whatever the
//! targets: the distortion energy is a barrier and every move is checked exactly.
struct MapTargets {
  std::vector<Vec3> directions;  //!< #V unit vectors (or empty: no data term)
  std::vector<double> weights;   //!< #V, finite, >= 0 (relative; 0: free)
  double strength = 1000.0;
  [[nodiscard]] bool empty() const { return directions.empty(); }
};

inline constexpr double kDefaultAngleWeight = 0.1;

struct SphereMapOptions {
  SphereMapMethod method = SphereMapMethod::Auto;
  //! Reduce area distortion: with Auto, choose Progressive; with Conformal or Tutte, follow with
  //! flip-free optimization of `energy` from that map.
  bool area_balance = true;
  StretchEnergy energy = StretchEnergy::AreaAndAngle;
  //! α above: the weight of the angle term. Smaller gives more equal areas and more shear. Unset:
  //! kDefaultAngleWeight (make_compatible chooses per grid: default_angle_weight).
  std::optional<double> angle_weight;
  //! Optimization iterations (a global preconditioned step plus a local sweep) at full resolution.
  int max_iterations = 40;
  //! Iterations stop when one lowers the energy by less than this fraction of its excess over the
  //! lower bound (the energy of a distortion-free map).
  double tolerance = 3e-3;
  //! Called with the stage name and the fraction done.
  ProgressCallback progress;
  //! Pull the map towards these directions (Progressive and improve_sphere_map only).
  MapTargets targets;
};

//! What a map cost and how good it is. Area ratio of a triangle = (spherical area / 4π) /
//! (surface area / total area); quasi-conformal ratio = σ_max/σ_min of the linear map from the
//! surface triangle to the chord triangle on the sphere.
struct SphereMapReport {
  std::string method;              //!< what produced the result, e.g. "progressive" or "conformal"
  std::string fallback_reason;     //!< why the requested method was replaced; empty when it was not
  int flips_before_repair = 0;     //!< flipped or degenerate triangles of the first (fast) map
  double mean_log_area_ratio = 0;  //!< surface-area-weighted mean |log area ratio|
  double min_area_ratio = 0;
  double max_area_ratio = 0;
  double mean_qc = 0;  //!< surface-area-weighted mean quasi-conformal ratio
  double max_qc = 0;
  double min_spherical_area = 0;  //!< smallest spherical triangle area (steradians)
  int sweeps = 0;                 //!< optimization iterations (global step + local sweep) at full resolution
  double energy = 0;              //!< final energy / its lower bound (1: no distortion); 0 if none
  std::vector<std::pair<std::string, double>> stage_seconds;  //!< wall time per stage, in order
  double target_rms = 0;  //!< with targets: their weighted RMS angle to the map's directions (radians)
};

struct SphereMap {
  std::vector<Vec3> directions;  //!< #V unit vectors (unused vertices get +z)
  SphereMapReport report;
};

//! Exact bijectivity test of a map (see the header comment).
struct BijectivityCheck {
  int flipped = 0;          //!< triangles with det[u_a, u_b, u_c] < 0
  int degenerate = 0;       //!< det = 0, or a non-finite direction
  double total_area = 0.0;  //!< Σ signed spherical areas; 4π for a bijective map
  [[nodiscard]] bool bijective() const;
};

//! \pre every index in `triangles` < directions.size().
[[nodiscard]] BijectivityCheck check_sphere_map(const std::vector<Tri>& triangles, const std::vector<Vec3>& directions);

//! "auto", "conformal", "tutte", "progressive" (`param --method`). \throw InvalidInput for another name.
[[nodiscard]] SphereMapMethod parse_sphere_map_method(std::string_view name);

//! The spherical map of `mesh`.
//! \pre closed, manifold, one component, genus 0 (see require_morphable), consistently oriented.
//! \throw TopologyError "mesh: <reason>" otherwise; InvalidInput for bad options (targets of the
//! wrong size, negative or non-finite weights, targets with a method other than Progressive or Auto);
//! SolverError when the numerics fail.
[[nodiscard]] SphereMap sphere_map(const TriMesh& mesh, const SphereMapOptions& options = {});

//! Lowers the distortion energy (options.energy, plus the targets' data term) of a bijective map by flip-free vertex
//! moves (each checked exactly); the result stays bijective. For a map made elsewhere, to continue one, or to fit one
//! to targets.
//! \pre as sphere_map, and check_sphere_map(mesh.triangles, directions).bijective().
//! \throw TopologyError for a bad mesh, InvalidInput when `directions` is not a bijective map of it.
[[nodiscard]] SphereMap improve_sphere_map(const TriMesh& mesh, std::vector<Vec3> directions,
                                           const SphereMapOptions& options = {});

//! A bijective map near `directions`, which may fold (a correspondence's targets put on the mesh):
//! the vertices of its folded triangles and a few rings around them are untangled under the
//! distortion energy plus the targets' data term, the rest stays where it is; the result is
//! checked exactly. Returns nothing when the folds do not open or the result does not cover the
//! sphere once (a region mapped inside out as a whole); then make the map coarse to fine with the
//! targets (sphere_map) instead.
//! \pre as sphere_map. \throw TopologyError for a bad mesh, InvalidInput for bad options or sizes.
[[nodiscard]] std::optional<SphereMap> untangle_sphere_map(const TriMesh& mesh, std::vector<Vec3> directions,
                                                           const SphereMapOptions& options = {});

//! Maps many meshes of one connectivity (animation frames, the shapes of a CompatibleSet): keeps
//! the validation, the edge topology, the collapse hierarchy (its order is chosen from the first
//! geometry; it is valid for any) and the sparse Cholesky analyses. One map() at a time.
class SphereMapper {
 public:
  //! \pre `triangles` as sphere_map requires. \throw TopologyError otherwise.
  SphereMapper(std::vector<Tri> triangles, int num_vertices, SphereMapOptions options = {});
  ~SphereMapper();
  SphereMapper(SphereMapper&&) noexcept;
  SphereMapper& operator=(SphereMapper&&) noexcept;

  //! \throw InvalidInput when positions.size() != num_vertices or the options are bad;
  //! TopologyError for non-finite positions; SolverError as sphere_map.
  [[nodiscard]] SphereMap map(const std::vector<Vec3>& positions);

 private:
  friend SphereMap sphere_map(const TriMesh& mesh, const SphereMapOptions& options);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mm
