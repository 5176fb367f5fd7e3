#include "multimorph/param/laplacian.h"

#include <tbb/task_arena.h>

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "multimorph/core/errors.h"
#include "multimorph/param/detail/supernodal_solve.h"

namespace mm {

std::vector<double> cotangent_weights(const TriMesh& mesh, const MeshTopology& topo) {
  constexpr double kMaxCot = 1e5;
  std::vector<double> w(topo.edges.size(), 0.0);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Tri& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      // Half-edge 3f+k runs t[k] -> t[k+1]; its opposite corner is t[k+2].
      const Vec3& o = mesh.positions[t[(k + 2) % 3]];
      const Vec3 a = mesh.positions[t[k]] - o, b = mesh.positions[t[(k + 1) % 3]] - o;
      const double cross = a.cross(b).norm(), dot = a.dot(b);
      double cot = cross > 0 ? dot / cross : (dot >= 0 ? kMaxCot : -kMaxCot);
      cot = std::clamp(cot, -kMaxCot, kMaxCot);
      if (!std::isfinite(cot)) cot = 0.0;
      w[topo.halfedge_edge[3 * f + k]] += 0.5 * cot;
    }
  }
  return w;
}

int clamp_weights(std::vector<double>& weights, double fraction) {
  double mean = 0.0;
  for (double w : weights) mean += std::abs(w);
  mean = weights.empty() ? 1.0 : mean / static_cast<double>(weights.size());
  if (!(mean > 0)) mean = 1.0;
  const double floor = fraction * mean;
  int raised = 0;
  for (double& w : weights)
    if (!(w >= floor)) {
      w = floor;
      ++raised;
    }
  return raised;
}

Eigen::SparseMatrix<double> laplacian_matrix(int nv, const std::vector<Edge>& edges, const std::vector<double>& w) {
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(4 * edges.size());
  for (size_t e = 0; e < edges.size(); ++e) {
    const int i = edges[e].v0, j = edges[e].v1;
    trip.emplace_back(i, j, -w[e]);
    trip.emplace_back(j, i, -w[e]);
    trip.emplace_back(i, i, w[e]);
    trip.emplace_back(j, j, w[e]);
  }
  Eigen::SparseMatrix<double> L(nv, nv);
  L.setFromTriplets(trip.begin(), trip.end());
  return L;
}

Eigen::SparseMatrix<double> cotangent_laplacian(const TriMesh& mesh) {
  const MeshTopology topo = build_topology(mesh);
  return laplacian_matrix(mesh.num_vertices(), topo.edges, cotangent_weights(mesh, topo));
}

struct SparseCholesky::Impl {
  // LLᵀ (not CHOLMOD's automatic LDLᵀ for small matrices) so that an indefinite matrix fails;
  // the factor itself is read by our substitution (Eigen keeps it protected).
  struct Solver : Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> {
    [[nodiscard]] const cholmod_factor* factor() const { return m_cholmodFactor; }
  };
  Solver solver;
  std::unique_ptr<detail::SupernodalSolve> substitution;  // the analyzed structure's schedule
  bool analyzed = false;

  explicit Impl(Ordering ordering) {
    solver.cholmod().print = 0;              // failures are reported by SolverError, not on stderr
    if (ordering == Ordering::least_fill) {  // a slower analysis, a sparser factor: faster solves
      solver.cholmod().nmethods = 1;
      solver.cholmod().method[0].ordering = CHOLMOD_METIS;
      // Supernodes amalgamated with fewer explicit zeros than CHOLMOD's default (0.8, 0.1, 0.05 of
      // a supernode's entries for < 4, < 16, < 48 columns): a substitution reads every zero, the
      // factorization gains from large supernodes. On bench_rigid's 100k-vertex Laplacian: 5.9M
      // entries against 6.6M, solves ~13 % faster, the factorization ~0.05 s slower.
      solver.cholmod().zrelax[0] = 0.2;
      solver.cholmod().zrelax[1] = 0.02;
      solver.cholmod().zrelax[2] = 0.01;
      return;
    }
    // AMD ordering only. CHOLMOD's default tries AMD, then METIS when the fill looks high; on
    // mesh Laplacians that costs more than it saves (conformal map of a 992k-face mesh, same
    // minute: 7.4-8.1 s with the default, 5.3-6.3 s with AMD alone).
    solver.cholmod().nmethods = 1;
    solver.cholmod().method[0].ordering = CHOLMOD_AMD;
  }
  std::vector<Eigen::Index> outer, inner;  // the analyzed pattern

  [[nodiscard]] bool same_pattern(const Eigen::SparseMatrix<double>& A) const {
    if (!analyzed || !A.isCompressed() || static_cast<size_t>(A.outerSize() + 1) != outer.size() ||
        static_cast<size_t>(A.nonZeros()) != inner.size())
      return false;
    for (Eigen::Index j = 0; j <= A.outerSize(); ++j)
      if (A.outerIndexPtr()[j] != outer[j]) return false;
    for (Eigen::Index k = 0; k < A.nonZeros(); ++k)
      if (A.innerIndexPtr()[k] != inner[k]) return false;
    return true;
  }
};

SparseCholesky::SparseCholesky(Ordering ordering) : impl_(std::make_unique<Impl>(ordering)) {}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

void SparseCholesky::analyze(const Eigen::SparseMatrix<double>& A) {
  Eigen::SparseMatrix<double> C = A;
  C.makeCompressed();
  impl_->solver.analyzePattern(C);
  impl_->substitution.reset();
  impl_->analyzed = true;
  impl_->outer.assign(C.outerIndexPtr(), C.outerIndexPtr() + C.outerSize() + 1);
  impl_->inner.assign(C.innerIndexPtr(), C.innerIndexPtr() + C.nonZeros());
}

void SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  if (!impl_->same_pattern(A)) analyze(A);
  impl_->solver.factorize(A);
  if (impl_->solver.info() != Eigen::Success)
    throw SolverError("sparse Cholesky factorization failed (matrix not positive definite)");
  const cholmod_factor* L = impl_->solver.factor();
  if (!L || !L->is_super || !L->is_ll || L->itype != CHOLMOD_INT || L->xtype != CHOLMOD_REAL)
    throw SolverError("sparse Cholesky factorization gave no supernodal LL' factor");
  if (!impl_->substitution)
    impl_->substitution = std::make_unique<detail::SupernodalSolve>(*L, tbb::this_task_arena::max_concurrency());
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& B) const {
  if (!impl_->substitution || impl_->solver.info() != Eigen::Success)
    throw SolverError("sparse Cholesky solve before a successful factorization");
  if (B.rows() != impl_->solver.rows())
    throw SolverError("sparse Cholesky solve: " + std::to_string(B.rows()) + " rows for a " +
                      std::to_string(impl_->solver.rows()) + "-row factor");
  Eigen::MatrixXd X(B.rows(), B.cols());
  impl_->substitution->solve(*impl_->solver.factor(), B.data(), X.data(), static_cast<int>(B.cols()));
  if (!X.allFinite()) throw SolverError("sparse Cholesky solve failed");
  return X;
}

bool SparseCholesky::analyzed() const { return impl_->analyzed; }

}  // namespace mm
