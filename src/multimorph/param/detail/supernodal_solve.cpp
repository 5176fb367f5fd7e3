// Supernodal substitution (see the header). Supernode j holds columns super[j]..super[j+1]−1 of
// L, dense, column-major with leading dimension rows = pi[j+1] − pi[j]: first the diagonal block,
// then the rows below it, whose row indices are s[pi[j] + cols ..].
#include "multimorph/param/detail/supernodal_solve.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>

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

// Solves L_jj z = y for supernode j's own columns, in place.
[[gnu::always_inline]] inline void forward_diagonal_body(const Factor& f, int j, Slot* y) {
  const int cols = f.cols(j), rows = f.rows(j);
  const double* Lx = f.x + f.px[j];
  Slot* z = y + f.super[j];
  for (int c = 0; c < cols; ++c) {  // by column
    const double* l = Lx + static_cast<size_t>(c) * rows;
    const Lanes zc = z[c].v / l[c];
    z[c].v = zc;
    for (int i = c + 1; i < cols; ++i) z[i].v -= l[i] * zc;
  }
}

// Subtracts L_below z from the rows first..last−1 below supernode j's block: from y itself, or
// from `delta` (indexed by top_slot) for rows of the top while subtrees run in parallel.
[[gnu::always_inline]] inline void forward_below_body(const Factor& f, int j, int first, int last, Slot* y, Slot* delta,
                                                      const int* top_slot) {
  const int cols = f.cols(j), rows = f.rows(j), count = last - first;
  if (count <= 0) return;
  const double* Lx = f.x + f.px[j] + cols + first;
  const int* row_index = f.s + f.pi[j] + cols + first;
  const Slot* z = y + f.super[j];
  thread_local std::vector<Slot> scratch;
  scratch.assign(count, Slot{});
  Slot* sum = scratch.data();  // L_below z
  int c = 0;
  for (; c + 4 <= cols; c += 4) {  // four columns per sweep down the rows: L read in order
    const double* l = Lx + static_cast<size_t>(c) * rows;
    const Lanes z0 = z[c].v, z1 = z[c + 1].v, z2 = z[c + 2].v, z3 = z[c + 3].v;
    for (int i = 0; i < count; ++i)
      sum[i].v += (l[i] * z0 + l[rows + i] * z1) + (l[2 * rows + i] * z2 + l[3 * rows + i] * z3);
  }
  for (; c < cols; ++c) {
    const double* l = Lx + static_cast<size_t>(c) * rows;
    const Lanes zc = z[c].v;
    for (int i = 0; i < count; ++i) sum[i].v += l[i] * zc;
  }
  for (int i = 0; i < count; ++i) {
    const int row = row_index[i];
    (delta && top_slot[row] >= 0 ? delta[top_slot[row]].v : y[row].v) -= sum[i].v;
  }
}

// Subtracts L_belowᵀ y_below from supernode j's values in its columns first..last−1 (first a
// multiple of 4, so that any split sums in the same order).
[[gnu::always_inline]] inline void backward_below_body(const Factor& f, int j, int first, int last, Slot* y) {
  const int cols = f.cols(j), rows = f.rows(j), below = rows - cols;
  if (below == 0) return;
  const double* Lx = f.x + f.px[j] + cols;
  const int* row_index = f.s + f.pi[j] + cols;
  Slot* z = y + f.super[j];
  thread_local std::vector<Slot> scratch;
  scratch.resize(below);
  Slot* known = scratch.data();  // the solved values of the rows below
  for (int i = 0; i < below; ++i) known[i] = y[row_index[i]];
  int c = first;
  for (; c + 4 <= last; c += 4) {  // four columns per sweep: each known value read once for them
    const double* l = Lx + static_cast<size_t>(c) * rows;
    Lanes s0{}, s1{}, s2{}, s3{};
    for (int i = 0; i < below; ++i) {
      s0 += l[i] * known[i].v;
      s1 += l[rows + i] * known[i].v;
      s2 += l[2 * rows + i] * known[i].v;
      s3 += l[3 * rows + i] * known[i].v;
    }
    z[c].v -= s0, z[c + 1].v -= s1, z[c + 2].v -= s2, z[c + 3].v -= s3;
  }
  for (; c < last; ++c) {
    const double* l = Lx + static_cast<size_t>(c) * rows;
    Lanes even{}, odd{};  // two partial sums: half the dependency chain
    int i = 0;
    for (; i + 2 <= below; i += 2) even += l[i] * known[i].v, odd += l[i + 1] * known[i + 1].v;
    if (i < below) even += l[i] * known[i].v;
    z[c].v -= even + odd;
  }
}

// Solves L_jjᵀ z = y for supernode j's own columns, in place.
[[gnu::always_inline]] inline void backward_diagonal_body(const Factor& f, int j, Slot* y) {
  const int cols = f.cols(j), rows = f.rows(j);
  const double* Lx = f.x + f.px[j];
  Slot* z = y + f.super[j];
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
struct Kernels {
  const char* name;
  void (*forward_diagonal)(const Factor&, int, Slot*);
  void (*forward_below)(const Factor&, int, int, int, Slot*, Slot*, const int*);
  void (*backward_below)(const Factor&, int, int, int, Slot*);
  void (*backward_diagonal)(const Factor&, int, Slot*);
};
#define MM_SUPERNODAL_KERNELS(SUFFIX, ATTRIBUTE)                                                                \
  ATTRIBUTE void forward_diagonal_##SUFFIX(const Factor& f, int j, Slot* y) { forward_diagonal_body(f, j, y); } \
  ATTRIBUTE void forward_below_##SUFFIX(const Factor& f, int j, int first, int last, Slot* y, Slot* delta,      \
                                        const int* top_slot) {                                                  \
    forward_below_body(f, j, first, last, y, delta, top_slot);                                                  \
  }                                                                                                             \
  ATTRIBUTE void backward_below_##SUFFIX(const Factor& f, int j, int first, int last, Slot* y) {                \
    backward_below_body(f, j, first, last, y);                                                                  \
  }                                                                                                             \
  ATTRIBUTE void backward_diagonal_##SUFFIX(const Factor& f, int j, Slot* y) { backward_diagonal_body(f, j, y); }
MM_SUPERNODAL_KERNELS(generic, )
constexpr Kernels kGeneric{"generic", forward_diagonal_generic, forward_below_generic, backward_below_generic,
                           backward_diagonal_generic};
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
MM_SUPERNODAL_KERNELS(avx2, [[gnu::target("avx2,fma")]])
constexpr Kernels kAvx2{"avx2", forward_diagonal_avx2, forward_below_avx2, backward_below_avx2, backward_diagonal_avx2};
std::atomic<bool> generic_only{false};
const Kernels& kernels() {
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return avx2 && !generic_only ? kAvx2 : kGeneric;
}
#else
std::atomic<bool> generic_only{false};
const Kernels& kernels() { return kGeneric; }
#endif
#undef MM_SUPERNODAL_KERNELS

// The top's supernodes are few and large, and each depends on the one before: their rows below
// (forward) and columns (backward) are split across threads when there are this many entries.
constexpr int kParallelEntries = 1 << 15;
constexpr int kRowsPerTask = 64, kColumnsPerTask = 16;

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
  const Kernels& kernel = kernels();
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
        for (int j : subtrees_[t]) {
          kernel.forward_diagonal(f, j, y.data());
          kernel.forward_below(f, j, 0, f.rows(j) - f.cols(j), y.data(), delta[t].data(), top_slot_.data());
        }
      },
      tbb::simple_partitioner());
  for (int c = 0; c < n_ && parts > 0; ++c)
    if (top_slot_[c] >= 0)
      for (const std::vector<Slot>& d : delta) y[c].v += d[top_slot_[c]].v;
  for (int j : top_) {
    kernel.forward_diagonal(f, j, y.data());
    const int below = f.rows(j) - f.cols(j);
    if (static_cast<double>(below) * f.cols(j) < kParallelEntries) {
      kernel.forward_below(f, j, 0, below, y.data(), nullptr, nullptr);
      continue;
    }
    tbb::parallel_for(tbb::blocked_range<int>(0, below, kRowsPerTask), [&](const tbb::blocked_range<int>& rows) {
      kernel.forward_below(f, j, rows.begin(), rows.end(), y.data(), nullptr, nullptr);
    });
  }

  // Lᵀ y'' = y': the top from the root down, then the subtrees in parallel (each writes only its
  // own rows and reads only its ancestors').
  for (auto j = top_.rbegin(); j != top_.rend(); ++j) {
    const int cols = f.cols(*j);
    if (static_cast<double>(f.rows(*j) - cols) * cols < kParallelEntries) {
      kernel.backward_below(f, *j, 0, cols, y.data());
    } else {
      const int groups = (cols + kColumnsPerTask - 1) / kColumnsPerTask;
      tbb::parallel_for(0, groups, [&](int g) {
        kernel.backward_below(f, *j, g * kColumnsPerTask, std::min(cols, (g + 1) * kColumnsPerTask), y.data());
      });
    }
    kernel.backward_diagonal(f, *j, y.data());
  }
  tbb::parallel_for(
      0, parts,
      [&](int t) {
        for (auto j = subtrees_[t].rbegin(); j != subtrees_[t].rend(); ++j) {
          kernel.backward_below(f, *j, 0, f.cols(*j), y.data());
          kernel.backward_diagonal(f, *j, y.data());
        }
      },
      tbb::simple_partitioner());

  tbb::parallel_for(tbb::blocked_range<int>(0, n_, 4096), [&](const tbb::blocked_range<int>& range) {
    for (int i = range.begin(); i < range.end(); ++i)
      for (int r = 0; r < k; ++r) X[static_cast<size_t>(r) * n_ + f.permuted(i)] = y[i].v[r];
  });
}

void SupernodalSolve::use_generic_kernels(bool generic) { generic_only = generic; }

const char* SupernodalSolve::kernels_name() { return kernels().name; }

void SupernodalSolve::solve(const cholmod_factor& L, const double* B, double* X, int k) const {
  for (int first = 0; first < k; first += 4)
    solve_block(L, B + static_cast<size_t>(first) * n_, X + static_cast<size_t>(first) * n_, std::min(4, k - first));
}

}  // namespace mm::detail
