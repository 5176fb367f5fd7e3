#pragma once
//! Forward and back substitution with a CHOLMOD supernodal factor P A Pᵀ = L Lᵀ (not installed
//! API; SparseCholesky::solve's engine). CHOLMOD's own cholmod_solve calls BLAS once per
//! supernode, which for the few right-hand sides of a mesh (its x, y, z) and the small supernodes
//! of a mesh Laplacian costs far more than reading the factor. Here each supernode is one pass of
//! plain loops over the factor with four right-hand sides in one vector (AVX2 where the CPU has
//! it); the subtrees of the supernodal elimination tree that do not depend on each other run in
//! parallel, and the few large supernodes above them split their rows below (forward) and their
//! columns (backward) across threads: on a 100k-vertex Laplacian with 3 right-hand sides, 0.3 of
//! CHOLMOD's time on 2 cores (bench_rigid).
#include <cholmod.h>

#include <vector>

namespace mm::detail {

class SupernodalSolve {
 public:
  //! The schedule for `L`'s structure (supernodal, int indices): subtrees for `threads` threads.
  SupernodalSolve(const cholmod_factor& L, int threads);

  //! X = A⁻¹ B with the factor's current values; B and X n by k, column-major, k ≥ 1 (any; solved
  //! four columns at a time). Safe to call from several threads at once.
  void solve(const cholmod_factor& L, const double* B, double* X, int k) const;

  //! Tests: the plain x86-64 loops even where the CPU has AVX2 (every solver in the process).
  static void use_generic_kernels(bool generic);
  //! The loops a solve runs now: "avx2" or "generic".
  [[nodiscard]] static const char* kernels_name();

 private:
  // Up to four right-hand sides (k ≤ 4), B and X n by k.
  void solve_block(const cholmod_factor& L, const double* B, double* X, int k) const;

  int n_ = 0;
  std::vector<std::vector<int>> subtrees_;  // the supernodes of each independent subtree, ascending
  std::vector<int> top_;                    // the others (ancestors of the subtrees), ascending
  std::vector<int> top_slot_;               // per column: its index among the top's columns, or -1
  int top_columns_ = 0;
};

}  // namespace mm::detail
