// Tests of param/laplacian.h: cotangent weights and Laplacian, weight clamping, sparse Cholesky.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <Eigen/SparseCholesky>
#include <cmath>
#include <random>
#include <string>

#include "multimorph/core/errors.h"
#include "multimorph/param/detail/supernodal_solve.h"
#include "multimorph/param/laplacian.h"
#include "test_meshes.h"

namespace mm {
namespace {

//! An n x n grid of the unit square in the plane z = 0, jittered, two triangles per cell.
TriMesh plane_grid(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3 / n, 0.3 / n);
  TriMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool inner = i > 0 && j > 0 && i < n && j < n;
      m.positions.push_back({double(i) / n + (inner ? jitter(rng) : 0), double(j) / n + (inner ? jitter(rng) : 0), 0});
    }
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

TEST(CotangentLaplacian, SymmetricRowsSumToZeroPositiveSemidefinite) {
  const TriMesh m = test::grid_torus(10, 8);  // any mesh will do; closed here
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(m);
  ASSERT_EQ(L.rows(), m.num_vertices());
  EXPECT_LT((Eigen::SparseMatrix<double>(L.transpose()) - L).norm(), 1e-12);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(L.rows());
  EXPECT_LT((L * ones).norm(), 1e-10);
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (int k = 0; k < 5; ++k) {
    Eigen::VectorXd x(L.rows());
    for (int i = 0; i < x.size(); ++i) x[i] = g(rng);
    EXPECT_GE(x.dot(L * x), -1e-10);
  }
}

TEST(CotangentLaplacian, LinearFunctionsAreHarmonicInsideAPlanarMesh) {
  const TriMesh m = plane_grid(8, 5);
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(m);
  Eigen::VectorXd x(m.num_vertices()), y(m.num_vertices());
  for (int i = 0; i < m.num_vertices(); ++i) {
    x[i] = m.positions[i].x();
    y[i] = 2 * m.positions[i].y() - 0.5 * m.positions[i].x();
  }
  const Eigen::VectorXd lx = L * x, ly = L * y;
  for (int j = 1; j < 8; ++j)
    for (int i = 1; i < 8; ++i) {
      EXPECT_NEAR(lx[j * 9 + i], 0.0, 1e-12);
      EXPECT_NEAR(ly[j * 9 + i], 0.0, 1e-12);
    }
  // xᵀ L x = Σ w_ij (x_i - x_j)² = ∫ |∇x|² = the area of the unit square.
  EXPECT_NEAR(x.dot(L * x), 1.0, 1e-12);
}

TEST(CotangentLaplacian, DegenerateTriangleGivesFiniteWeights) {
  TriMesh m = test::octahedron();
  m.positions[4] = m.positions[0];  // collapse a vertex onto another: zero-area faces
  const MeshTopology topo = build_topology(m);
  for (double w : cotangent_weights(m, topo)) EXPECT_TRUE(std::isfinite(w));
}

TEST(ClampWeights, RaisesNegativeAndTinyWeights) {
  std::vector<double> w = {1.0, -0.5, 2.0, 1e-9, 0.5};
  const int raised = clamp_weights(w, 0.01);
  EXPECT_EQ(raised, 2);
  for (double x : w) EXPECT_GE(x, 0.01 * 0.8 - 1e-15);  // mean |w| = 0.8
  EXPECT_EQ(w[0], 1.0);
}

TEST(SparseCholesky, SolvesAndReusesItsAnalysis) {
  const TriMesh m = test::grid_torus(12, 9);
  Eigen::SparseMatrix<double> A = cotangent_laplacian(m);
  for (int i = 0; i < A.rows(); ++i) A.coeffRef(i, i) += 0.1;
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 2);
  SparseCholesky chol;
  EXPECT_FALSE(chol.analyzed());
  chol.factorize(A);
  EXPECT_TRUE(chol.analyzed());
  EXPECT_LT((A * chol.solve(B) - B).norm(), 1e-9 * B.norm());
  // Same pattern, other values.
  Eigen::SparseMatrix<double> A2 = A;
  for (int i = 0; i < A2.rows(); ++i) A2.coeffRef(i, i) += 1.0;
  chol.factorize(A2);
  EXPECT_LT((A2 * chol.solve(B) - B).norm(), 1e-9 * B.norm());
}

TEST(SparseCholesky, ANewPatternIsAnalyzedAgain) {
  // Same size and non-zero count, other pattern: the old analysis must not be reused.
  auto tridiagonal = [](int n, int skip) {
    Eigen::SparseMatrix<double> A(n, n);
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < n; ++i) t.emplace_back(i, i, 4.0);
    for (int i = 0; i + skip < n; ++i) {
      t.emplace_back(i + skip, i, -1.0);
      t.emplace_back(i, i + skip, -1.0);
    }
    A.setFromTriplets(t.begin(), t.end());
    return A;
  };
  const Eigen::SparseMatrix<double> A = tridiagonal(50, 1), B = tridiagonal(50, 2);
  ASSERT_NE(A.nonZeros(), 0);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Ones(50, 1);
  SparseCholesky chol;
  chol.factorize(A);
  EXPECT_LT((A * chol.solve(b) - b).norm(), 1e-10);
  chol.factorize(B);
  EXPECT_LT((B * chol.solve(b) - b).norm(), 1e-10);
}

// A positive definite system the size of a mesh's: a torus's cotangent Laplacian plus 1e-3 I.
Eigen::SparseMatrix<double> shifted_torus_laplacian(int n, int m) {
  Eigen::SparseMatrix<double> A = cotangent_laplacian(test::grid_torus(n, m));
  for (int i = 0; i < A.rows(); ++i) A.coeffRef(i, i) += 1e-3;
  return A;
}

// Large enough that the substitution runs its subtrees in parallel (wherever TBB has 2+ threads),
// with every column count the solve groups differently (1, 3, 4, and 6 = 4 + 2).
TEST(SparseCholesky, SubstitutionMatchesASimplicialFactorForAnyColumnCount) {
  const Eigen::SparseMatrix<double> A = shifted_torus_laplacian(160, 120);
  const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> reference(A);
  ASSERT_EQ(reference.info(), Eigen::Success);
  for (const auto ordering : {SparseCholesky::Ordering::fast_analysis, SparseCholesky::Ordering::least_fill}) {
    SparseCholesky chol(ordering);
    chol.factorize(A);
    for (int k : {1, 3, 4, 6}) {
      const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), k);
      const Eigen::MatrixXd expected = reference.solve(B);
      const Eigen::MatrixXd X = chol.solve(B);
      EXPECT_LT((X - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff()) << k << " columns";
      EXPECT_LT((A * X - B).norm(), 1e-9 * B.norm()) << k << " columns";
    }
  }
}

// The substitution's loops are compiled for any x86-64 and for AVX2 (chosen at run time); both
// must give the simplicial factor's answer.
TEST(SparseCholesky, PlainAndAvx2SubstitutionsAgree) {
  const Eigen::SparseMatrix<double> A = shifted_torus_laplacian(160, 120);
  SparseCholesky chol(SparseCholesky::Ordering::least_fill);
  chol.factorize(A);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 3);
  const std::string chosen_kernels = detail::SupernodalSolve::kernels_name();
  const Eigen::MatrixXd chosen = chol.solve(B);
  detail::SupernodalSolve::use_generic_kernels(true);
  EXPECT_STREQ(detail::SupernodalSolve::kernels_name(), "generic");
  const Eigen::MatrixXd plain = chol.solve(B);
  detail::SupernodalSolve::use_generic_kernels(false);
  EXPECT_LT((A * plain - B).norm(), 1e-9 * B.norm());
  EXPECT_LT((plain - chosen).cwiseAbs().maxCoeff(), 1e-12 * chosen.cwiseAbs().maxCoeff());
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) EXPECT_EQ(chosen_kernels, "avx2");
#endif
}

TEST(SparseCholesky, ConcurrentSolvesGiveTheSequentialResults) {
  const Eigen::SparseMatrix<double> A = shifted_torus_laplacian(120, 100);
  SparseCholesky chol(SparseCholesky::Ordering::least_fill);
  chol.factorize(A);
  std::vector<Eigen::MatrixXd> B, expected;
  for (int t = 0; t < 8; ++t) {
    B.push_back(Eigen::MatrixXd::Random(A.rows(), 1 + t % 3));
    expected.push_back(chol.solve(B.back()));
  }
  std::vector<Eigen::MatrixXd> X(B.size());
  tbb::parallel_for(0, static_cast<int>(B.size()), [&](int t) { X[t] = chol.solve(B[t]); });
  for (size_t t = 0; t < B.size(); ++t) EXPECT_EQ(X[t], expected[t]) << "solve " << t;
}

TEST(SparseCholesky, SolveBeforeFactorizeOrWithWrongRowsThrows) {
  SparseCholesky chol;
  EXPECT_THROW((void)chol.solve(Eigen::MatrixXd::Ones(3, 1)), SolverError);
  Eigen::SparseMatrix<double> A(3, 3);
  for (int i = 0; i < 3; ++i) A.insert(i, i) = 2.0;
  chol.factorize(A);
  EXPECT_THROW((void)chol.solve(Eigen::MatrixXd::Ones(4, 1)), SolverError);
  EXPECT_TRUE(chol.solve(Eigen::MatrixXd::Ones(3, 2)).isApprox(Eigen::MatrixXd::Constant(3, 2, 0.5), 1e-15));
}

TEST(SparseCholesky, NotPositiveDefiniteThrowsSolverError) {
  Eigen::SparseMatrix<double> A(3, 3);
  A.insert(0, 0) = 1;
  A.insert(1, 1) = -1;
  A.insert(2, 2) = 1;
  SparseCholesky chol;
  EXPECT_THROW(chol.factorize(A), SolverError);
}

}  // namespace
}  // namespace mm
