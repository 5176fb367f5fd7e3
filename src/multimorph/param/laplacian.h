#pragma once
//! Discrete Laplacians of a triangle mesh, and a sparse Cholesky solver (CHOLMOD) that keeps its
//! symbolic analysis for repeated factorizations of one sparsity pattern.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <vector>

#include "multimorph/core/topology.h"
#include "multimorph/core/tri_mesh.h"

namespace mm {

//! Per-edge cotangent weights, #E in `topo.edges` order: w_e = (cot α + cot β) / 2 over the angles
//! opposite e. A degenerate triangle's cotangents are clamped to ±1e5 (finite, never NaN).
//! Negative weights (obtuse neighbours) are kept; see clamp_weights.
[[nodiscard]] std::vector<double> cotangent_weights(const TriMesh& mesh, const MeshTopology& topo);

//! Raises every weight to at least `fraction` × the mean absolute weight (so all are positive:
//! then a Dirichlet problem with convex boundary is a Tutte/Floater embedding). Returns how many
//! weights were raised.
int clamp_weights(std::vector<double>& weights, double fraction);

//! L, #V by #V, symmetric: L_ij = -w_ij for each edge ij, L_ii = Σ_j w_ij. Positive semi-definite
//! for non-negative weights (the stiffness matrix; libigl's cotmatrix is -L).
[[nodiscard]] Eigen::SparseMatrix<double> laplacian_matrix(int num_vertices, const std::vector<Edge>& edges,
                                                           const std::vector<double>& weights);

//! The cotangent Laplacian L of `mesh` (as laplacian_matrix with cotangent_weights).
//! \throw TopologyError for indices out of range.
[[nodiscard]] Eigen::SparseMatrix<double> cotangent_laplacian(const TriMesh& mesh);

//! Cholesky factorization A = L Lᵀ of a sparse symmetric positive definite matrix (CHOLMOD,
//! supernodal, fill-reducing ordering). The symbolic analysis is done once per sparsity pattern
//! and reused by later factorize() calls.
class SparseCholesky {
 public:
  //! How the rows are ordered to limit fill-in. fast_analysis: AMD alone (the cheapest analysis,
  //! for matrices factored for a few solves); least_fill: nested dissection (METIS), for a factor
  //! solved with many times (on a 100k-vertex sphere mesh: 4.8M nonzeros in L against AMD's 6.3M).
  enum class Ordering { fast_analysis, least_fill };
  explicit SparseCholesky(Ordering ordering = Ordering::fast_analysis);
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;

  //! Symbolic analysis of A's pattern (lower triangle read). Called by factorize when needed.
  void analyze(const Eigen::SparseMatrix<double>& A);
  //! Numeric factorization; re-analyzes when A's (compressed) pattern differs from the analyzed one.
  //! \throw SolverError when A is not positive definite.
  void factorize(const Eigen::SparseMatrix<double>& A);
  //! X = A⁻¹ B, B n by k, by our supernodal substitution (param/detail/supernodal_solve.h: the
  //! columns side by side, independent subtrees in parallel). Safe to call from several threads.
  //! \throw SolverError before a successful factorize, for a wrong row count, or a result that is
  //! not finite.
  [[nodiscard]] Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;
  [[nodiscard]] bool analyzed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mm
