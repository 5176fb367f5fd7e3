// Supernodal substitution (see the header). Supernode j holds columns super[j]..super[j+1]−1 of
// L, dense, column-major with leading dimension rows = pi[j+1] − pi[j]: first the diagonal block,
// then the rows below it, whose row indices are s[pi[j] + cols ..].
#include "multimorph/param/detail/supernodal_solve.h"

#include <tbb/blocked_range.h>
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

// Four right-hand sides side by side, one vector per column of L (unused lanes are zero): every
// entry of L is read once per substitution and used four times, one broadcast and one vector
// multiply-add, where reading the factor once per right-hand side made the substitution about
// that many times slower. A supernode's own columns are contiguous in y and solved in place.
using Lanes = double __attribute__((vector_size(32)));
// Stored in this: without AVX the compiler aligns a 32-byte vector to 16 bytes only, and AVX code
// would assume 32.
struct alignas(32) Slot {
  Lanes v;
};

// Solves L_jj z = y for supernode j's columns, then subtracts L_below z from the rows below:
// y itself, or `delta` (indexed by top_slot) for rows of the top while subtrees run in parallel.
[[gnu::always_inline]] inline void forward_body(const Factor& f, int j, Slot* y, Slot* delta, const int* top_slot) {
  const int c0 = f.super[j], cols = f.cols(j), rows = f.rows(j), below = rows - cols;
  const double* Lx = f.x + f.px[j];
  const int* row_index = f.s + f.pi[j];
  Slot* z = y + c0;
  for (int c = 0; c < cols; ++c) {  // the diagonal block, by column
    const double* l = Lx + static_cast<size_t>(c) * rows;
    const Lanes zc = z[c].v / l[c];
    z[c].v = zc;
    for (int i = c + 1; i < cols; ++i) z[i].v -= l[i] * zc;
  }
  if (below == 0) return;
  thread_local std::vector<Slot> scratch;
  scratch.assign(below, Slot{});
  Slot* sum = scratch.data();  // L_below z
  int c = 0;
  for (; c + 4 <= cols; c += 4) {  // four columns per sweep down the rows below: L read in order
    const double* l = Lx + static_cast<size_t>(c) * rows + cols;
    const Lanes z0 = z[c].v, z1 = z[c + 1].v, z2 = z[c + 2].v, z3 = z[c + 3].v;
    for (int i = 0; i < below; ++i)
      sum[i].v += (l[i] * z0 + l[rows + i] * z1) + (l[2 * rows + i] * z2 + l[3 * rows + i] * z3);
  }
  for (; c < cols; ++c) {
    const double* l = Lx + static_cast<size_t>(c) * rows + cols;
    const Lanes zc = z[c].v;
    for (int i = 0; i < below; ++i) sum[i].v += l[i] * zc;
  }
  for (int i = 0; i < below; ++i) {
    const int row = row_index[cols + i];
    (delta && top_slot[row] >= 0 ? delta[top_slot[row]].v : y[row].v) -= sum[i].v;
  }
}

// Subtracts L_belowᵀ y_below from supernode j's values, then solves L_jjᵀ z = that.
[[gnu::always_inline]] inline void backward_body(const Factor& f, int j, Slot* y) {
  const int c0 = f.super[j], cols = f.cols(j), rows = f.rows(j), below = rows - cols;
  const double* Lx = f.x + f.px[j];
  const int* row_index = f.s + f.pi[j];
  Slot* z = y + c0;
  if (below > 0) {
    thread_local std::vector<Slot> scratch;
    scratch.resize(below);
    Slot* known = scratch.data();  // the solved values of the rows below
    for (int i = 0; i < below; ++i) known[i] = y[row_index[cols + i]];
    int c = 0;
    for (; c + 4 <= cols; c += 4) {  // four columns per sweep: each known value read once for them
      const double* l = Lx + static_cast<size_t>(c) * rows + cols;
      Lanes s0{}, s1{}, s2{}, s3{};
      for (int i = 0; i < below; ++i) {
        s0 += l[i] * known[i].v;
        s1 += l[rows + i] * known[i].v;
        s2 += l[2 * rows + i] * known[i].v;
        s3 += l[3 * rows + i] * known[i].v;
      }
      z[c].v -= s0, z[c + 1].v -= s1, z[c + 2].v -= s2, z[c + 3].v -= s3;
    }
    for (; c < cols; ++c) {
      const double* l = Lx + static_cast<size_t>(c) * rows + cols;
      Lanes even{}, odd{};  // two partial sums: half the dependency chain
      int i = 0;
      for (; i + 2 <= below; i += 2) even += l[i] * known[i].v, odd += l[i + 1] * known[i + 1].v;
      if (i < below) even += l[i] * known[i].v;
      z[c].v -= even + odd;
    }
  }
  for (int c = cols - 1; c >= 0; --c) {
    const double* l = Lx + static_cast<size_t>(c) * rows;
    Lanes even = z[c].v, odd{};
    int i = c + 1;
    for (; i + 2 <= cols; i += 2) even -= l[i] * z[i].v, odd += l[i + 1] * z[i + 1].v;
    if (i < cols) even -= l[i] * z[i].v;
    z[c].v = (even - odd) / l[c];
  }
}

// The same loops compiled twice: for any x86-64 (two lanes per instruction) and, chosen at run
// time, for AVX2 with fused multiply-add (four).
void forward_generic(const Factor& f, int j, Slot* y, Slot* delta, const int* top_slot) {
  forward_body(f, j, y, delta, top_slot);
}
void backward_generic(const Factor& f, int j, Slot* y) { backward_body(f, j, y); }
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
[[gnu::target("avx2,fma")]] void forward_avx2(const Factor& f, int j, Slot* y, Slot* delta, const int* top_slot) {
  forward_body(f, j, y, delta, top_slot);
}
[[gnu::target("avx2,fma")]] void backward_avx2(const Factor& f, int j, Slot* y) { backward_body(f, j, y); }
bool has_avx2() { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"); }
#else
constexpr auto forward_avx2 = forward_generic;
constexpr auto backward_avx2 = backward_generic;
bool has_avx2() { return false; }
#endif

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

void SupernodalSolve::solve_block(const cholmod_factor& L, const double* B, double* X, int k) const {
  const Factor f(L);
  const bool avx2 = has_avx2();
  const auto forward = avx2 ? forward_avx2 : forward_generic;
  const auto backward = avx2 ? backward_avx2 : backward_generic;
  std::vector<Slot> y(n_);  // P B, gathered in parallel (a scattered read: 10 % of the solve on one core)
  tbb::parallel_for(tbb::blocked_range<int>(0, n_, 4096), [&](const tbb::blocked_range<int>& range) {
    for (int i = range.begin(); i < range.end(); ++i)
      for (int r = 0; r < k; ++r) y[i].v[r] = B[static_cast<size_t>(r) * n_ + f.permuted(i)];
  });

  // L y' = y: the subtrees in parallel (their updates of the top's rows kept apart and added in a
  // fixed order, so the result does not depend on the scheduling), then the top in order.
  const int parts = static_cast<int>(subtrees_.size());
  std::vector<std::vector<Slot>> delta(parts);
  tbb::parallel_for(
      0, parts,
      [&](int t) {
        delta[t].assign(top_columns_, Slot{});
        for (int j : subtrees_[t]) forward(f, j, y.data(), delta[t].data(), top_slot_.data());
      },
      tbb::simple_partitioner());
  for (int c = 0; c < n_ && parts > 0; ++c)
    if (top_slot_[c] >= 0)
      for (const std::vector<Slot>& d : delta) y[c].v += d[top_slot_[c]].v;
  for (int j : top_) forward(f, j, y.data(), nullptr, top_slot_.data());

  // Lᵀ y'' = y': the top from the root down, then the subtrees in parallel (each writes only its
  // own rows and reads only its ancestors').
  for (auto j = top_.rbegin(); j != top_.rend(); ++j) backward(f, *j, y.data());
  tbb::parallel_for(
      0, parts,
      [&](int t) {
        for (auto j = subtrees_[t].rbegin(); j != subtrees_[t].rend(); ++j) backward(f, *j, y.data());
      },
      tbb::simple_partitioner());

  tbb::parallel_for(tbb::blocked_range<int>(0, n_, 4096), [&](const tbb::blocked_range<int>& range) {
    for (int i = range.begin(); i < range.end(); ++i)
      for (int r = 0; r < k; ++r) X[static_cast<size_t>(r) * n_ + f.permuted(i)] = y[i].v[r];
  });
}

void SupernodalSolve::solve(const cholmod_factor& L, const double* B, double* X, int k) const {
  for (int first = 0; first < k; first += 4)
    solve_block(L, B + static_cast<size_t>(first) * n_, X + static_cast<size_t>(first) * n_, std::min(4, k - first));
}

}  // namespace mm::detail
