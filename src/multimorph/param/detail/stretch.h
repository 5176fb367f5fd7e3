#pragma once
//! The distortion energy of a sphere map and its flip-free optimizer (not installed API): shared by
//! the progressive embedding (on a mesh that changes as collapses are undone), improve_sphere_map
//! and fit_sphere_map (which adds a data term pulling vertices towards target directions).
//!
//! Energies of a face with reference area A (the surface area it stands for), Dirichlet energy
//! W = A‖J‖² = ½ Σ cot θ_k |e_k|² (J: surface triangle -> chord triangle) and map area
//! a = det[x_i, x_j, x_k] / 2 (so det J = a / A, and a -> 0 at a flip):
//!   AreaAndAngle:       A (α (σ1/σ2 + σ2/σ1) + 1/det J)         = (α A W + A²) / a
//!                       (MIPS plus an area term, as AMIPS, Fu, Liu & Guo 2015; its det J term
//!                       sums to a constant on the sphere and is left out: on a coarse mesh,
//!                       where Σ a is not quite constant, it would pull the polyhedron flat)
//!   SymmetricDirichlet: A (α ‖J‖² + ‖J⁻¹‖²)                     = W (α + A² / a²)
//! Both grow without bound as a -> 0 (down to det J = 1e-12, below which they continue finite):
//! barriers that keep every move away from a flip; the exact predicate has the last word.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "multimorph/core/progress.h"
#include "multimorph/core/tri_mesh.h"
#include "multimorph/param/laplacian.h"

namespace mm::detail {

enum class StretchKind { AreaAndAngle, SymmetricDirichlet };

struct StretchOptions {
  StretchKind kind = StretchKind::AreaAndAngle;
  double angle_weight = 0.1;
  int max_iterations = 40;
  double tolerance = 3e-3;
  ProgressCallback progress;
  //! Keeps the analysis of the full-resolution system between calls (may be null).
  SparseCholesky* final_solver = nullptr;
  //! Optional data term (MapTargets in sphere_map.h), on the mesh's own vertex numbering.
  const std::vector<Vec3>* targets = nullptr;
  const std::vector<double>* target_weights = nullptr;
  double target_strength = 0;
};

struct StretchStats {
  int iterations = 0;        //!< final-resolution iterations (global step + local sweep)
  double energy = 0;         //!< final energy / its lower bound
  int retried_splits = 0;    //!< vertex split placement directions that failed
  int repaired_splits = 0;   //!< neighbourhood repairs before a split could be placed
  double split_seconds = 0;  //!< undoing collapses and placing the vertices
  double level_seconds = 0;  //!< optimization at intermediate levels
  double final_seconds = 0;  //!< optimization at full resolution
};

//! The energy on the alive part of a mesh (tris, vf), the map X, and the moves that lower it: every
//! accepted position keeps every face positive (exact predicate). The members are the state the
//! progressive embedding updates as it undoes collapses.
class Stretch {
 public:
  Stretch(const TriMesh& mesh, const StretchOptions& o)
      : P_(mesh.positions),
        original_(&mesh.triangles),
        alpha_(o.angle_weight),
        area_kind_(o.kind == StretchKind::AreaAndAngle) {}

  std::vector<Tri> tris;
  std::vector<std::vector<int>> vf;        // alive faces of each vertex
  std::vector<Vec3> X;                     // the map
  std::vector<double> mass, S;             // per vertex: area mass; Σ regularized area of its faces
  std::vector<double> area;                // per face: regularized surface area of its triangle
  std::vector<std::array<double, 3>> cot;  // per face: cotangent at each slot (regularized)
  std::vector<double> rep;                 // per face: the surface area it stands for
  double scale = 1.0;                      // reference areas times this sum to the map's
  // Optional data term (fit_sphere_map): Σ_x pull[x] |X[x] - target[x]|² is added to the energy.
  std::vector<Vec3> target;  // empty: no data term
  std::vector<double> pull;
  std::vector<char> pinned;  // vertices that never move (empty: none)
  // Untangling (untangle_stretch): > 0 replaces the map area a by χ(a, ε) = (a + √(ε² + a²)) / 2 with
  // ε = untangle x the face's reference area, finite and decreasing in a for every a, and moves
  // are no longer checked for positivity, so that folded faces can open.
  double untangle = 0;

  void init_storage(int nv, int nf);

  //! Regularized area and cotangents of face f's current triangle in 3D.
  void face_geometry(int f);

  void vertex_sum(int x);

  //! Each vertex's mass, spread over its faces by area.
  void face_rep(int f);

  struct Kernel {
    double e, e_w, e_a, e_wa, e_aa;  // energy and partials in (w, a); e_ww = 0 for both kinds
  };

  //! The barrier of one face, and its partials, from the Dirichlet energy w, the map area a and the
  //! reference area k (scaled).
  Kernel kernel(double w, double a, double k) const;

  Kernel barrier(double w, double a, double k) const;

  //! Energy of face f with the vertex at slot s moved to xi (finite: positivity is checked exactly
  //! by the callers).
  double face_energy(int f, int s, const Vec3& xi) const;

  double face_energy(int f) const { return face_energy(f, 0, X[tris[f][0]]); }

  double vertex_energy(int i, const Vec3& xi) const;

  bool positive_at(int i, const Vec3& xi) const;
  bool is_pinned(int i) const { return !pinned.empty() && pinned[i]; }

  //! Energy and gradient (3D) of the faces of vertex i and, with T (a tangent basis at x_i), the
  //! Hessian in that basis (2x2); `reach` = the largest squared edge at i.
  void derivatives(int i, double& e, Vec3& g, const Eigen::Matrix<double, 3, 2>* T, Eigen::Matrix2d* H,
                   double& reach) const;

  //! One projected-Newton step of vertex i on the sphere, flip-free backtracking line search.
  //! Returns whether it moved by more than a negligible amount.
  bool newton(int i);

  //! Refresh the reference data of the alive part, and the scale.
  void recompute(const std::vector<int>& verts, const std::vector<int>& faces);

  double total_energy(const std::vector<int>& faces) const;
  //! The data term over `verts` (0 without one).
  double pull_energy(const std::vector<int>& verts) const;
  double energy(const std::vector<int>& verts, const std::vector<int>& faces) const {
    return total_energy(faces) + pull_energy(verts);
  }

  //! Lower bound of the energy over all maps with the same reference areas.
  double energy_bound(const std::vector<int>& faces) const;

  bool all_positive(const std::vector<int>& faces) const;

  //! Greedy colouring of the alive vertices: no two of one colour share a face.
  std::vector<std::vector<int>> colour(const std::vector<int>& verts) const;

  //! Gauss-Seidel sweep over the active vertices, colour by colour in parallel. Afterwards the
  //! active ones are those that moved and their neighbours.
  void sweep(const std::vector<std::vector<int>>& classes, const std::vector<int>& verts, std::vector<char>& active,
             std::vector<char>& moved);

  // Sobolev-preconditioned gradient steps: the reference Dirichlet form (+ a little mass) is the
  // metric, factorized once per call of optimize(); these move large regions at once, which
  // local sweeps cannot (e.g. area flowing from a wine glass's stem to its bowl).
  struct Global {
    std::vector<int> index;
    SparseCholesky own;
    SparseCholesky* chol = &own;
    double step = 1.0;
    std::vector<Vec3> backup;
  };

  void prepare_global(const std::vector<int>& verts, const std::vector<int>& faces, Global& G) const;

  bool global_step(const std::vector<int>& verts, const std::vector<int>& faces, Global& G, double& e);

  //! Iterations (a global step when `global`, then a local sweep) until one lowers the energy by
  //! less than `tol` times its excess over the lower bound and less than `tol_rel` times itself,
  //! or `max` iterations. Returns the count.
  int optimize(const std::vector<int>& verts, const std::vector<int>& faces, int max, double tol, double tol_rel,
               bool global, double* energy_ratio = nullptr, SparseCholesky* solver = nullptr);

 private:
  const std::vector<Vec3>& P_;
  const std::vector<Tri>* original_;
  double alpha_;
  bool area_kind_;
};

//! The data term of `options` on st (target and pull), the pull scaled so that a weighted mean
//! squared chord error m costs target_strength x m times the energy's lower bound on the sphere.
void set_targets(Stretch& st, const StretchOptions& options);

//! Per-vertex masses: a third of the regularized area of each face.
[[nodiscard]] std::vector<double> fine_masses(const TriMesh& mesh, const Stretch& st);

//! A Stretch over the whole of `mesh` with map `u` (all vertices and faces alive).
void init_full(Stretch& st, const TriMesh& mesh, const std::vector<Vec3>& u);

//! Flip-free sweeps of the stretch energy from a bijective map of the full mesh.
StretchStats optimize_stretch(const TriMesh& mesh, std::vector<Vec3>& u, const StretchOptions& options);

//! Untangles a map that folds (a correspondence's targets put on the mesh): the vertices of its
//! non-positive faces and a few rings around them move, minimizing the energy with the map area
//! regularized (Garanzha, Kaporin, Kudryavtseva, Protais, Ray & Sokolov 2021, "Foldover-free maps
//! in 50 lines of code": ε lowered as the smallest det J rises), the rest stays. Where a region
//! will not open, a region of more rings around the faces it left folded tries again. Returns
//! whether every face is positive (exact predicate); `u` is then that map. The caller checks that
//! it covers the sphere once.
bool untangle_stretch(const TriMesh& mesh, std::vector<Vec3>& u, const StretchOptions& options);

//! Optimizer thresholds shared by every caller.
inline constexpr double kLevelTolerance = 3e-3;     // of the excess energy
inline constexpr double kLevelRelTolerance = 3e-4;  // of the energy
inline constexpr double kFinalRelShare = 1.0 / 30;  // final: of the energy, times the tolerance

}  // namespace mm::detail
