// Supernodal substitution (see the header). Supernode j holds columns super[j]..super[j+1]−1 of
// L, dense, column-major with leading dimension rows = pi[j+1] − pi[j]: first the diagonal block,
// then the rows below it, whose row indices are s[pi[j] + cols ..].
#include "multimorph/param/detail/supernodal_solve.h"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace mm::detail {

namespace {

struct Factor {
  const int *super, *pi, *px, *s, *perm;
  const double* x;
  explicit Factor(const cholmod_factor& L)
      : super(static_cast<const int*>(L.super)),
        pi(static_cast<const int*>(L.pi)),
        px(static_cast<const int*>(L.px)),
        s(static_cast<const int*>(L.s)),
        perm(static_cast<const int*>(L.Perm)),
        x(static_cast<const double*>(L.x)) {}
  [[nodiscard]] int cols(int j) const { return super[j + 1] - super[j]; }
  [[nodiscard]] int rows(int j) const { return pi[j + 1] - pi[j]; }
  [[nodiscard]] int permuted(int i) const { return perm ? perm[i] : i; }
};

// Σ a[i] b[i] in eight partial sums (vectorized without reassociating one long sum).
double dot(const double* a, const double* b, int n) {
  double part[8] = {};
  int i = 0;
  for (; i + 8 <= n; i += 8)
    for (int q = 0; q < 8; ++q) part[q] += a[i + q] * b[i + q];
  for (int q = 0; i < n; ++i, ++q) part[q] += a[i] * b[i];
  return ((part[0] + part[4]) + (part[1] + part[5])) + ((part[2] + part[6]) + (part[3] + part[7]));
}

// Solves L_jj z = y for supernode j's columns, then subtracts L_below z from the rows below:
// y itself, or `delta` (indexed by top_slot) for rows of the top while subtrees run in parallel.
template <int K>
void forward(const Factor& f, int j, double* y, double* delta, const std::vector<int>& top_slot) {
  const int c0 = f.super[j], cols = f.cols(j), rows = f.rows(j), below = rows - cols;
  const double* Lx = f.x + f.px[j];
  const int* row_index = f.s + f.pi[j];
  thread_local std::vector<double> scratch;
  scratch.assign(static_cast<size_t>(K) * rows, 0.0);
  double* z = scratch.data();  // z[r * cols + c]: the supernode's values, per right-hand side
  double* sum = z + K * cols;  // sum[r * below + i]: L_below z
  for (int c = 0; c < cols; ++c)
    for (int r = 0; r < K; ++r) z[r * cols + c] = y[static_cast<size_t>(c0 + c) * K + r];
  for (int c = 0; c < cols; ++c) {  // the diagonal block, by column
    const double* l = Lx + static_cast<size_t>(c) * rows;
    for (int r = 0; r < K; ++r) {
      double* zr = z + r * cols;
      const double zc = zr[c] /= l[c];
      for (int i = c + 1; i < cols; ++i) zr[i] -= l[i] * zc;
    }
  }
  for (int c = 0; c < cols; ++c)
    for (int r = 0; r < K; ++r) y[static_cast<size_t>(c0 + c) * K + r] = z[r * cols + c];
  if (below == 0) return;
  int c = 0;
  for (; c + 4 <= cols; c += 4) {  // four columns per sweep down the rows below: L read in order
    const double* l = Lx + static_cast<size_t>(c) * rows + cols;
    for (int r = 0; r < K; ++r) {
      const double* zr = z + r * cols + c;
      double* sr = sum + r * below;
      for (int i = 0; i < below; ++i)
        sr[i] += l[i] * zr[0] + l[rows + i] * zr[1] + l[2 * rows + i] * zr[2] + l[3 * rows + i] * zr[3];
    }
  }
  for (; c < cols; ++c) {
    const double* l = Lx + static_cast<size_t>(c) * rows + cols;
    for (int r = 0; r < K; ++r) {
      const double zc = z[r * cols + c];
      double* sr = sum + r * below;
      for (int i = 0; i < below; ++i) sr[i] += l[i] * zc;
    }
  }
  for (int i = 0; i < below; ++i) {
    const int row = row_index[cols + i];
    double* target =
        delta && top_slot[row] >= 0 ? delta + static_cast<size_t>(top_slot[row]) * K : y + static_cast<size_t>(row) * K;
    for (int r = 0; r < K; ++r) target[r] -= sum[r * below + i];
  }
}

// Subtracts L_belowᵀ y_below from supernode j's values, then solves L_jjᵀ z = that.
template <int K>
void backward(const Factor& f, int j, double* y) {
  const int c0 = f.super[j], cols = f.cols(j), rows = f.rows(j), below = rows - cols;
  const double* Lx = f.x + f.px[j];
  const int* row_index = f.s + f.pi[j];
  thread_local std::vector<double> scratch;
  scratch.resize(static_cast<size_t>(K) * rows);
  double* z = scratch.data();    // z[r * cols + c]
  double* known = z + K * cols;  // known[r * below + i]: the solved values of the rows below
  for (int c = 0; c < cols; ++c)
    for (int r = 0; r < K; ++r) z[r * cols + c] = y[static_cast<size_t>(c0 + c) * K + r];
  for (int i = 0; i < below; ++i)
    for (int r = 0; r < K; ++r) known[r * below + i] = y[static_cast<size_t>(row_index[cols + i]) * K + r];
  if (below > 0)
    for (int c = 0; c < cols; ++c) {
      const double* l = Lx + static_cast<size_t>(c) * rows + cols;
      for (int r = 0; r < K; ++r) z[r * cols + c] -= dot(l, known + r * below, below);
    }
  for (int c = cols - 1; c >= 0; --c) {
    const double* l = Lx + static_cast<size_t>(c) * rows;
    for (int r = 0; r < K; ++r) {
      double* zr = z + r * cols;
      zr[c] = (zr[c] - dot(l + c + 1, zr + c + 1, cols - c - 1)) / l[c];
    }
  }
  for (int c = 0; c < cols; ++c)
    for (int r = 0; r < K; ++r) y[static_cast<size_t>(c0 + c) * K + r] = z[r * cols + c];
}

}  // namespace

SupernodalSolve::SupernodalSolve(const cholmod_factor& L, int threads) : n_(static_cast<int>(L.n)) {
  const Factor f(L);
  const int supernodes = static_cast<int>(L.nsuper);
  // The supernodal elimination tree: a supernode's parent holds the first row below its block.
  std::vector<int> supernode_of(n_), parent(supernodes, -1);
  std::vector<std::vector<int>> children(supernodes);
  std::vector<double> work(supernodes);  // entries of L below each supernode, itself included
  for (int j = 0; j < supernodes; ++j)
    for (int c = f.super[j]; c < f.super[j + 1]; ++c) supernode_of[c] = j;
  for (int j = 0; j < supernodes; ++j) {  // children come before parents
    work[j] += static_cast<double>(f.rows(j)) * f.cols(j);
    if (f.rows(j) > f.cols(j)) {
      parent[j] = supernode_of[f.s[f.pi[j] + f.cols(j)]];
      children[parent[j]].push_back(j);
      work[parent[j]] += work[j];
    }
  }
  std::vector<int> roots;
  double total = 0;
  for (int j = 0; j < supernodes; ++j)
    if (parent[j] < 0) roots.push_back(j), total += work[j];

  // Split the heaviest subtree (its root joins the top) until each is a small share of the work;
  // small factors are not split at all (a parallel pass would cost more than it saves).
  std::vector<char> in_top(supernodes, 0);
  if (threads > 1 && total > 2e5) {
    const double share = total / (4.0 * threads);
    while (!roots.empty()) {
      const auto heaviest =
          std::max_element(roots.begin(), roots.end(), [&](int a, int b) { return work[a] < work[b]; });
      if (work[*heaviest] <= share) break;
      const int j = *heaviest;
      roots.erase(heaviest);
      in_top[j] = 1;
      roots.insert(roots.end(), children[j].begin(), children[j].end());
    }
    std::sort(roots.begin(), roots.end(), [&](int a, int b) { return work[a] > work[b]; });
  } else {
    std::fill(in_top.begin(), in_top.end(), 1);
    roots.clear();
  }
  std::vector<int> subtree_of(supernodes, -1);
  for (size_t t = 0; t < roots.size(); ++t) subtree_of[roots[t]] = static_cast<int>(t);
  for (int j = supernodes - 1; j >= 0; --j)  // parents before children
    if (!in_top[j] && subtree_of[j] < 0) subtree_of[j] = subtree_of[parent[j]];
  subtrees_.assign(roots.size(), {});
  top_slot_.assign(n_, -1);
  for (int j = 0; j < supernodes; ++j) {
    if (!in_top[j]) {
      subtrees_[subtree_of[j]].push_back(j);
      continue;
    }
    top_.push_back(j);
    for (int c = f.super[j]; c < f.super[j + 1]; ++c) top_slot_[c] = top_columns_++;
  }
}

template <int K>
void SupernodalSolve::solve_columns(const cholmod_factor& L, const double* B, double* X, int ld) const {
  const Factor f(L);
  std::vector<double> y(static_cast<size_t>(n_) * K);  // P B, the right-hand sides side by side
  for (int i = 0; i < n_; ++i)
    for (int r = 0; r < K; ++r) y[static_cast<size_t>(i) * K + r] = B[static_cast<size_t>(r) * ld + f.permuted(i)];

  // L y' = y: the subtrees in parallel (their updates of the top's rows kept apart and added in a
  // fixed order, so the result does not depend on the scheduling), then the top in order.
  const int parts = static_cast<int>(subtrees_.size());
  std::vector<std::vector<double>> delta(parts);
  tbb::parallel_for(
      0, parts,
      [&](int t) {
        delta[t].assign(static_cast<size_t>(top_columns_) * K, 0.0);
        for (int j : subtrees_[t]) forward<K>(f, j, y.data(), delta[t].data(), top_slot_);
      },
      tbb::simple_partitioner());
  for (int c = 0; c < n_ && parts > 0; ++c)
    if (top_slot_[c] >= 0)
      for (const std::vector<double>& d : delta)
        for (int r = 0; r < K; ++r) y[static_cast<size_t>(c) * K + r] += d[static_cast<size_t>(top_slot_[c]) * K + r];
  for (int j : top_) forward<K>(f, j, y.data(), nullptr, top_slot_);

  // Lᵀ y'' = y': the top from the root down, then the subtrees in parallel (each writes only its
  // own rows and reads only its ancestors').
  for (auto j = top_.rbegin(); j != top_.rend(); ++j) backward<K>(f, *j, y.data());
  tbb::parallel_for(
      0, parts,
      [&](int t) {
        for (auto j = subtrees_[t].rbegin(); j != subtrees_[t].rend(); ++j) backward<K>(f, *j, y.data());
      },
      tbb::simple_partitioner());

  for (int i = 0; i < n_; ++i)
    for (int r = 0; r < K; ++r) X[static_cast<size_t>(r) * ld + f.permuted(i)] = y[static_cast<size_t>(i) * K + r];
}

void SupernodalSolve::solve(const cholmod_factor& L, const double* B, double* X, int k) const {
  for (int first = 0; first < k; first += 4) {
    const double* b = B + static_cast<size_t>(first) * n_;
    double* x = X + static_cast<size_t>(first) * n_;
    switch (std::min(4, k - first)) {
      case 1:
        solve_columns<1>(L, b, x, n_);
        break;
      case 2:
        solve_columns<2>(L, b, x, n_);
        break;
      case 3:
        solve_columns<3>(L, b, x, n_);
        break;
      default:
        solve_columns<4>(L, b, x, n_);
        break;
    }
  }
}

}  // namespace mm::detail
