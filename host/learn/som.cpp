// The self-organising map: fast BMU, online and batch Kohonen training, QE/TE, JSON map files.
#include "som.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <immintrin.h>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <vector>

#include "random.hpp"

namespace wmaze::learn {

namespace {

constexpr const char* kFormat = "wmaze-som-1";

// Squared distances of x to every node. Blocks of 64 nodes stay in vector registers (GCC vector extensions; four
// zmm with AVX-512, eight ymm with AVX2, sixteen xmm on baseline x86-64: one version per ISA, the widest the CPU runs
// is picked at load time) while the dimensions run past. Every lane sums (c - x)^2 over the dimensions in the order
// d = 0, 1, ..., dim - 1, and this file is compiled without FMA contraction, so every version gives each node the
// float the plain scalar loop gives.
//
// With `prune` (partial distance search): the block holding `first_node` runs first, the others after it in index
// order, and `bound` is the smallest distance finished so far. A partial sum of non-negative terms never decreases
// (round-to-nearest addition is monotone), so once every lane of a block is above the bound, none of its nodes can be
// the minimum or tie with it: the block stops there (its distances unwritten, its smallest +inf). The first index of
// the minimum is then the same as over the exact distances. Before a block's full pass, the same sum over only the
// dimensions where x is not 0 (a few: the panels in view) is a cheaper lower bound: a sum over a subset of the terms,
// in the same order, never exceeds the full sum (induction on the dimensions, with the same monotonicity).
// For a finite codebook (what load and train give) no distance is NaN; an input with a NaN makes every distance
// NaN, every comparison false, and nothing is pruned.
using Float16 = float __attribute__((vector_size(64)));
using Float8 = float __attribute__((vector_size(32)));
using Float4 = float __attribute__((vector_size(16)));

constexpr int kBlock = 64;
constexpr int kCheckEvery = 8;  // dimensions between two pruning tests
constexpr int kMaxQuickDims = 256;  // inputs up to this size get the quick lower bound first

__attribute__((always_inline)) inline float smallest_lane(const Float4& m4) noexcept {
  const float a = m4[0] < m4[2] ? m4[0] : m4[2];
  const float b = m4[1] < m4[3] ? m4[1] : m4[3];
  return a < b ? a : b;
}
__attribute__((always_inline)) inline float smallest_lane(const Float8& m8) noexcept {
  const Float4 lo = __builtin_shufflevector(m8, m8, 0, 1, 2, 3);
  const Float4 hi = __builtin_shufflevector(m8, m8, 4, 5, 6, 7);
  return smallest_lane(lo < hi ? lo : hi);
}
__attribute__((always_inline)) inline float smallest_lane(const Float16& m16) noexcept {
  const Float8 lo = __builtin_shufflevector(m16, m16, 0, 1, 2, 3, 4, 5, 6, 7);
  const Float8 hi = __builtin_shufflevector(m16, m16, 8, 9, 10, 11, 12, 13, 14, 15);
  return smallest_lane(lo < hi ? lo : hi);
}

// One block's distances from `base` into out and its smallest one returned; with kPrune, +inf (out unwritten) as
// soon as it is certain that no node of the block comes within `bound`: first by the lower bound over the
// dimensions in `seen` (when given), then by the partial sums every kCheckEvery dimensions.
template <class V, bool kPrune>
__attribute__((always_inline)) inline float block_distances(const float* __restrict codebook, int nodes, int dim,
                                                           const float* __restrict x, int base, float bound,
                                                           const int* seen, int n_seen, float* __restrict out) noexcept {
  constexpr int kLanes = static_cast<int>(sizeof(V) / sizeof(float));
  constexpr int kVectors = kBlock / kLanes;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  V acc[kVectors] = {};
  if (kPrune && n_seen > 0) {
    // The same terms over a subset of the dimensions, summed in the same order, never exceed the full sum (by the
    // monotonicity above, each partial sum is at most the full sum's partial at the same dimension).
    for (int i = 0; i < n_seen; ++i) {
      const int d = seen[i];
      const float* at = codebook + static_cast<std::ptrdiff_t>(d) * nodes + base;
      for (int v = 0; v < kVectors; ++v) {
        V diff;
        std::memcpy(&diff, at + v * kLanes, sizeof diff);
        diff -= x[d];
        acc[v] += diff * diff;
      }
    }
    V m = acc[0];
    for (int v = 1; v < kVectors; ++v) m = acc[v] < m ? acc[v] : m;
    if (smallest_lane(m) > bound) return kInf;
    for (int v = 0; v < kVectors; ++v) acc[v] = V{};
  }
  const float* col = codebook + base;
  for (int d0 = 0; d0 < dim; d0 += kCheckEvery) {
    const int d1 = std::min(dim, d0 + kCheckEvery);
    for (int d = d0; d < d1; ++d, col += nodes) {
      const float xd = x[d];
      for (int v = 0; v < kVectors; ++v) {
        V diff;
        std::memcpy(&diff, col + v * kLanes, sizeof diff);
        diff -= xd;
        acc[v] += diff * diff;
      }
    }
    if (kPrune && d1 < dim) {
      V m = acc[0];
      for (int v = 1; v < kVectors; ++v) m = acc[v] < m ? acc[v] : m;
      if (smallest_lane(m) > bound) return kInf;
    }
  }
  V m = acc[0];
  for (int v = 0; v < kVectors; ++v) {
    std::memcpy(out + base + v * kLanes, &acc[v], sizeof acc[v]);
    m = acc[v] < m ? acc[v] : m;
  }
  return smallest_lane(m);
}

// V: the ISA's native float vector; a block is kBlock / lanes of them. Writes the distances (a pruned block's are
// left unwritten) and each block's smallest distance (+inf when pruned) to block_min; returns the smallest of all.
template <class V>
__attribute__((always_inline)) inline float distances_kernel(const float* __restrict codebook, int nodes, int dim,
                                                            const float* __restrict x, int first_node, bool prune,
                                                            float* __restrict out,
                                                            float* __restrict block_min) noexcept {
  constexpr int kLanes = static_cast<int>(sizeof(V) / sizeof(float));
  const int blocks = nodes / kBlock;
  const int first = first_node >= 0 && first_node < blocks * kBlock ? first_node / kBlock : 0;
  float bound = std::numeric_limits<float>::infinity();
  if (blocks > 0) {
    // The first block in full: nothing to compare with yet.
    bound = block_distances<V, false>(codebook, nodes, dim, x, first * kBlock, bound, nullptr, 0, out);
    block_min[first] = bound;
  }
  if (blocks > 1) {
    // The dimensions where x is not 0 (where a panel is seen: a few), for the quick lower bound, when they are few.
    int seen[kMaxQuickDims];
    int n_seen = 0;
    if (prune && dim <= kMaxQuickDims) {
      for (int d = 0; d < dim; ++d) {
        if (x[d] != 0.0F) seen[n_seen++] = d;  // a NaN is kept: its sums are NaN and never prune
      }
      if (2 * n_seen > dim) n_seen = 0;
    }
    for (int block = 0; block < blocks; ++block) {  // the others in index order
      if (block == first) continue;
      const float smallest =
          prune ? block_distances<V, true>(codebook, nodes, dim, x, block * kBlock, bound, seen, n_seen, out)
                : block_distances<V, false>(codebook, nodes, dim, x, block * kBlock, bound, nullptr, 0, out);
      block_min[block] = smallest;
      bound = smallest < bound ? smallest : bound;
    }
  }
  int base = blocks * kBlock;
  for (; base + kLanes <= nodes; base += kLanes) {
    V acc{};
    const float* col = codebook + base;
    for (int d = 0; d < dim; ++d, col += nodes) {
      V diff;
      std::memcpy(&diff, col, sizeof diff);
      diff -= x[d];
      acc += diff * diff;
    }
    std::memcpy(out + base, &acc, sizeof acc);
    const float smallest = smallest_lane(acc);
    bound = smallest < bound ? smallest : bound;
  }
  for (int n = base; n < nodes; ++n) {
    float acc = 0.0F;
    for (int d = 0; d < dim; ++d) {
      const float diff = codebook[static_cast<std::ptrdiff_t>(d) * nodes + n] - x[d];
      acc += diff * diff;
    }
    out[n] = acc;
    bound = acc < bound ? acc : bound;
  }
  return bound;
}

// One version per ISA (GCC function multi-versioning), each with vectors of its native width: a wider vector type
// than the ISA has is lowered through memory, ten times slower.
__attribute__((target("default"))) float squared_distances(const float* codebook, int nodes, int dim, const float* x,
                                                           int first_node, bool prune, float* out, float* block_min) noexcept {
  return distances_kernel<Float4>(codebook, nodes, dim, x, first_node, prune, out, block_min);
}
__attribute__((target("avx2"))) float squared_distances(const float* codebook, int nodes, int dim, const float* x,
                                                       int first_node, bool prune, float* out, float* block_min) noexcept {
  return distances_kernel<Float8>(codebook, nodes, dim, x, first_node, prune, out, block_min);
}
__attribute__((target("avx512f"))) float squared_distances(const float* codebook, int nodes, int dim, const float* x,
                                                           int first_node, bool prune, float* out, float* block_min) noexcept {
  return distances_kernel<Float16>(codebook, nodes, dim, x, first_node, prune, out, block_min);
}

// The first node whose distance is `best` (the smallest, as the kernel returned it; n - 1 when none is, as for a NaN
// minimum): the first block whose smallest distance it is, then the first node in it; the tail after the blocks last.
int first_index_of(const float* dist, const float* block_min, int n, float best) noexcept {
  const int blocks = n / kBlock;
  int first = std::min(blocks * kBlock, n - 1);
  for (int b = 0; b < blocks; ++b) {
    if (block_min[b] == best) {
      first = b * kBlock;
      break;
    }
  }
  while (first + 1 < n && dist[first] != best) {
    ++first;
  }
  return first;
}

// The BMU from rigorous bounds on every node's float distance, computed over only the dimensions where x is not 0 (a
// few: the panels in view), so that in the usual case no float distance is summed at all.
//
// Let D be node c's distance in real arithmetic, sum_d (c_d - x_d)^2, and F the float the exact kernels give (terms
// fl(fl(c_d - x_d)^2) summed in order). With u = 2^-24, n = dim: fl(c - x) = (c - x)(1 + e1), the square adds a
// (1 + e2) and at most 2^-150 when it underflows, and each of the n - 1 additions of non-negative terms a (1 + e);
// so (1 - (n + 2) u) D - n 2^-150 <= F <= (1 + 1.01 (n + 2) u) D + 1.01 n 2^-150 (for (n + 2) u <= 0.01).
// D is also Q + X - P, with Q = sum_d c_d^2 (kept per node in double, rounded only by its n - 1 additions of exact,
// non-negative squares), X = sum x_d^2 (double, exact squares, k additions) and P = sum 2 x_d c_d over the k
// dimensions where x is not 0, summed in float: each product and addition rounds once (and a product may underflow
// by 2^-150), and |2xc| <= x^2 + c^2, so |P - P*| <= 1.01 (k + 1) u (Q + X) + 1.01 k 2^-150. With v = 2^-53 the
// double roundings (Q, X, E = (Q + X) - P) add at most 4 (n + 2) v (Q + X). The bounds below take four times the
// double margin and twice the float ones, which also covers the roundings of computing them. Below kHugeDistance
// (Q and X; checked) no float here or in the exact sums overflows. Every node whose lower bound is above the
// smallest upper bound is farther than the minimum (F > lo > best_hi >= F_min): if one node remains it is the
// first index of the minimum (a tie would have left two); if several remain (about 1 search in 10,000 on the
// loop's perceptions), their float distances decide, in index order. Returns -1 when the bounds cannot be used (a
// NaN, an infinity or a huge value in x or in the result): the exact kernel decides then.
constexpr int kMaxBoundDims = 4096;
constexpr double kHugeDistance = 1e30;  // with Q and X below it, no float sum here or in the bounds overflows
constexpr int kBoundVectors = 8;  // accumulators at once: independent additions to keep the adders busy

// The dimensions where x is not 0, in order, into seen; returns how many. A NaN counts (X is then NaN and the exact
// kernel decides). Without a branch per dimension: which bins hold a panel is not predictable.
__attribute__((target("default"))) int seen_dimensions(const float* x, int dim, int* seen) noexcept {
  int k = 0;
  for (int d = 0; d < dim; ++d) {
    seen[k] = d;
    k += x[d] != 0.0F ? 1 : 0;
  }
  return k;
}
__attribute__((target("avx512f"))) int seen_dimensions(const float* x, int dim, int* seen) noexcept {
  int k = 0;
  __m512i index = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i step = _mm512_set1_epi32(16);
  for (int d = 0; d < dim; d += 16) {
    const int left = dim - d;
    const __mmask16 in = left >= 16 ? static_cast<__mmask16>(0xFFFF) : static_cast<__mmask16>((1U << left) - 1U);
    const __m512 v = _mm512_maskz_loadu_ps(in, x + d);
    const __mmask16 nonzero = _mm512_mask_cmp_ps_mask(in, v, _mm512_setzero_ps(), _CMP_NEQ_UQ);
    _mm512_mask_compressstoreu_epi32(seen + k, nonzero, index);
    k += __builtin_popcount(nonzero);
    index = _mm512_add_epi32(index, step);
  }
  return k;
}

// The winner of bounded_bmu_kernel once the bounds are known: the one node whose lower bound is at or below the
// smallest upper bound, or among several such (near ties, rare) the smallest float distance summed as the exact
// kernels do, the first in index order on equality.
inline int bounded_winner(const float* __restrict codebook, int nodes, int dim, const float* __restrict x,
                          const double* __restrict lo, double best_hi) noexcept {
  int count = 0;
  int winner = -1;
  for (int m = 0; m < nodes; ++m) {
    const bool candidate = lo[m] <= best_hi;
    count += candidate ? 1 : 0;
    winner = candidate ? m : winner;
  }
  if (count == 1) return winner;
  // Near ties (rare): the float distances of the nodes left, summed as the exact kernels do.
  winner = -1;
  float winner_d = 0.0F;
  for (int m = 0; m < nodes; ++m) {
    if (!(lo[m] <= best_hi)) continue;
    float acc = 0.0F;
    for (int d = 0; d < dim; ++d) {
      const float diff = codebook[static_cast<std::ptrdiff_t>(d) * nodes + m] - x[d];
      acc += diff * diff;
    }
    if (winner < 0 || acc < winner_d) {
      winner = m;
      winner_d = acc;
    }
  }
  return winner;
}

template <class VF, class HF, class VD>
__attribute__((always_inline)) inline int bounded_bmu_kernel(const float* __restrict codebook,
                                                             const double* __restrict norms, int nodes, int dim,
                                                             const float* __restrict x, double* __restrict lo) noexcept {
  constexpr int kLanes = static_cast<int>(sizeof(VF) / sizeof(float));
  constexpr int kHalf = kLanes / 2;
  static_assert(sizeof(VD) == sizeof(VF) && 2 * sizeof(HF) == sizeof(VF));
  int seen[kMaxBoundDims];
  float two_x[kMaxBoundDims];
  const int k = seen_dimensions(x, dim, seen);
  double xx = 0.0;
  for (int i = 0; i < k; ++i) {
    const double xd = x[seen[i]];
    xx += xd * xd;
    two_x[i] = 2.0F * x[seen[i]];  // exact: |x| < 1e15
  }
  if (!(xx < kHugeDistance)) return -1;
  const double spread = 16.0 * (dim + 2) * 0x1p-53 + 4.0 * (k + 1) * 0x1p-24;
  const double p_tiny = k * 0x1p-148;
  const double up = 1.0 + 2.0 * (dim + 2) * 0x1p-24;
  const double down = 1.0 - 2.0 * (dim + 2) * 0x1p-24;
  const double tiny = dim * 0x1p-148;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  VD best = VD{} + kInf;
  const auto finish_half = [&](VD p, int n) {
    VD q;
    std::memcpy(&q, norms + n, sizeof q);
    const VD qx = q + xx;
    const VD e = qx - p;
    const VD err = spread * qx + p_tiny;
    const VD hi = (e + err) * up + tiny;
    const VD l = (e - err) * down - tiny;
    std::memcpy(lo + n, &l, sizeof l);
    best = hi < best ? hi : best;
  };
  const auto finish = [&](VF p, int n) {
    HF lo_half;
    HF hi_half;
    std::memcpy(&lo_half, &p, sizeof lo_half);
    std::memcpy(&hi_half, reinterpret_cast<const char*>(&p) + sizeof lo_half, sizeof hi_half);
    finish_half(__builtin_convertvector(lo_half, VD), n);
    finish_half(__builtin_convertvector(hi_half, VD), n + kHalf);
  };
  int n = 0;
  for (; n + kBoundVectors * kLanes <= nodes; n += kBoundVectors * kLanes) {
    VF p[kBoundVectors] = {};
    for (int i = 0; i < k; ++i) {
      const float* col = codebook + static_cast<std::ptrdiff_t>(seen[i]) * nodes + n;
      const float t = two_x[i];
      for (int v = 0; v < kBoundVectors; ++v) {
        VF c;
        std::memcpy(&c, col + v * kLanes, sizeof c);
        p[v] += t * c;
      }
    }
    for (int v = 0; v < kBoundVectors; ++v) finish(p[v], n + v * kLanes);
  }
  for (; n + kLanes <= nodes; n += kLanes) {
    VF p = {};
    for (int i = 0; i < k; ++i) {
      VF c;
      std::memcpy(&c, codebook + static_cast<std::ptrdiff_t>(seen[i]) * nodes + n, sizeof c);
      p += two_x[i] * c;
    }
    finish(p, n);
  }
  double best_hi = kInf;
  for (int lane = 0; lane < kHalf; ++lane) best_hi = best[lane] < best_hi ? best[lane] : best_hi;
  for (; n < nodes; ++n) {
    float p = 0.0F;
    for (int i = 0; i < k; ++i) p += two_x[i] * codebook[static_cast<std::ptrdiff_t>(seen[i]) * nodes + n];
    const double qx = norms[n] + xx;
    const double e = qx - p;
    const double err = spread * qx + p_tiny;
    const double hi = (e + err) * up + tiny;
    lo[n] = (e - err) * down - tiny;
    best_hi = hi < best_hi ? hi : best_hi;
  }
  if (!(best_hi < kHugeDistance)) return -1;
  return bounded_winner(codebook, nodes, dim, x, lo, best_hi);
}

using Double8 = double __attribute__((vector_size(64)));
using Double4 = double __attribute__((vector_size(32)));
using Double2 = double __attribute__((vector_size(16)));
using Float2 = float __attribute__((vector_size(8)));

__attribute__((target("default"))) int bounded_bmu(const float* codebook, const double* norms,
                                                   int nodes, int dim, const float* x, double* lo) noexcept {
  return bounded_bmu_kernel<Float4, Float2, Double2>(codebook, norms, nodes, dim, x, lo);
}
__attribute__((target("avx2"))) int bounded_bmu(const float* codebook, const double* norms,
                                               int nodes, int dim, const float* x, double* lo) noexcept {
  return bounded_bmu_kernel<Float8, Float4, Double4>(codebook, norms, nodes, dim, x, lo);
}
__attribute__((target("avx512f"))) int bounded_bmu(const float* codebook, const double* norms,
                                                   int nodes, int dim, const float* x, double* lo) noexcept {
  return bounded_bmu_kernel<Float16, Float8, Double8>(codebook, norms, nodes, dim, x, lo);
}

double decay(double start, double end, double fraction) { return start * std::pow(end / start, fraction); }

}  // namespace

Som::Som(int width, int height, int dim) : width_(width), height_(height) {
  if (width < 1 || height < 1 || dim < 1) {
    throw std::invalid_argument("Som: width, height and dim must be >= 1");
  }
  codebook_ = Codebook::Zero(width * height, dim);
  refresh_norms();
}

void Som::set_codebook(const Codebook& codebook) {
  if (codebook.rows() != codebook_.rows() || codebook.cols() != codebook_.cols()) {
    throw std::invalid_argument("Som::set_codebook: shape does not match the map");
  }
  codebook_ = codebook;
  refresh_norms();
}

int Som::bmu(const float* x, int hint) const noexcept {
  constexpr int kStackNodes = 1024;
  const int n = nodes();
  if (norms_.size() == static_cast<std::size_t>(n) && dim() <= kMaxBoundDims) {
    int winner = -1;
    if (n <= kStackNodes) {
      double lo[kStackNodes];
      winner = bounded_bmu(codebook_.data(), norms_.data(), n, dim(), x, lo);
    } else {
      std::vector<double> lo(static_cast<std::size_t>(n));
      winner = bounded_bmu(codebook_.data(), norms_.data(), n, dim(), x, lo.data());
    }
    if (winner >= 0) return winner;
  }
  return exact_bmu(x, hint);
}

int Som::exact_bmu(const float* x, int hint) const noexcept {
  constexpr int kStackNodes = 1024;
  const int n = nodes();
  if (n <= kStackNodes) {
    float dist[kStackNodes];
    float block_min[kStackNodes / kBlock];
    const float best = squared_distances(codebook_.data(), n, dim(), x, hint, true, dist, block_min);
    return first_index_of(dist, block_min, n, best);
  }
  std::vector<float> dist(static_cast<std::size_t>(n) + static_cast<std::size_t>(n / kBlock));
  float* block_min = dist.data() + n;
  const float best = squared_distances(codebook_.data(), n, dim(), x, hint, true, dist.data(), block_min);
  return first_index_of(dist.data(), block_min, n, best);
}

void Som::refresh_norms() {
  const auto n = static_cast<std::size_t>(nodes());
  norms_.assign(n, 0.0);
  for (Eigen::Index d = 0; d < codebook_.cols(); ++d) {
    for (std::size_t node = 0; node < n; ++node) {
      const double c = codebook_(static_cast<Eigen::Index>(node), d);
      norms_[node] += c * c;  // exact square; the sum's rounding is in the bounds
    }
  }
  for (const double q : norms_) {
    if (!(q < kHugeDistance)) {
      norms_.clear();  // the exact kernel handles huge values, infinities and NaN
      return;
    }
  }
}

double Som::grid_distance_sq(int a, int b) const noexcept {
  const int dx = a % width_ - b % width_;
  const int dy = a / width_ - b / width_;
  return static_cast<double>(dx * dx + dy * dy);
}

void Som::init_from_samples(const Eigen::MatrixXf& data, std::mt19937_64& rng) {
  if (data.rows() != dim() || data.cols() < 1) {
    throw std::invalid_argument("Som::init_from_samples: data must be dim x N with N >= 1");
  }
  std::vector<Eigen::Index> order(static_cast<std::size_t>(data.cols()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  shuffle(std::span<Eigen::Index>(order), rng);
  for (int node = 0; node < nodes(); ++node) {
    // With fewer samples than nodes, samples repeat (in shuffled order).
    const Eigen::Index sample = order[static_cast<std::size_t>(node) % order.size()];
    codebook_.row(node) = data.col(sample).transpose();
  }
  refresh_norms();
}

void Som::train(const Eigen::MatrixXf& data, const SomTraining& schedule, std::mt19937_64& rng,
                const std::function<void(int, int)>& on_epoch) {
  if (data.rows() != dim() || data.cols() < 1) {
    throw std::invalid_argument("Som::train: data must be dim x N with N >= 1");
  }
  if (schedule.epochs < 1 || schedule.sigma_end <= 0.0 || schedule.eta_start <= 0.0 || schedule.eta_end <= 0.0) {
    throw std::invalid_argument("Som::train: epochs >= 1 and positive sigma/eta required");
  }
  norms_.clear();  // the codebook changes with every sample: the exact search until the end
  if (schedule.batch) {
    train_batch(data, schedule, on_epoch);
  } else {
    train_online(data, schedule, rng, on_epoch);
  }
  codebook_ = (codebook_.array().abs() < kNegligibleWeight).select(0.0f, codebook_);
  refresh_norms();
}

void Som::train_online(const Eigen::MatrixXf& data, const SomTraining& schedule, std::mt19937_64& rng,
                       const std::function<void(int, int)>& on_epoch) {
  const double sigma0 = schedule.sigma_start > 0.0 ? schedule.sigma_start : std::max(width_, height_) / 2.0;
  const auto samples = static_cast<std::size_t>(data.cols());
  const double steps = static_cast<double>(samples) * schedule.epochs;
  std::vector<Eigen::Index> order(samples);
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  Eigen::VectorXf rate(nodes());
  std::size_t t = 0;
  for (int epoch = 0; epoch < schedule.epochs; ++epoch) {
    shuffle(std::span<Eigen::Index>(order), rng);
    for (const Eigen::Index s : order) {
      const double fraction = steps > 1.0 ? static_cast<double>(t) / (steps - 1.0) : 1.0;
      const double sigma = decay(sigma0, schedule.sigma_end, fraction);
      const double eta = decay(schedule.eta_start, schedule.eta_end, fraction);
      const float* x = data.col(s).data();  // columns of a column-major matrix are contiguous
      const int winner = bmu(x);
      const double two_sigma_sq = 2.0 * sigma * sigma;
      for (int node = 0; node < nodes(); ++node) {
        rate[node] = static_cast<float>(eta * std::exp(-grid_distance_sq(node, winner) / two_sigma_sq));
      }
      for (Eigen::Index d = 0; d < codebook_.cols(); ++d) {
        codebook_.col(d).array() += rate.array() * (x[d] - codebook_.col(d).array());
      }
      ++t;
    }
    if (on_epoch) on_epoch(epoch + 1, schedule.epochs);
  }
}

void Som::train_batch(const Eigen::MatrixXf& data, const SomTraining& schedule,
                      const std::function<void(int, int)>& on_epoch) {
  const double sigma0 = schedule.sigma_start > 0.0 ? schedule.sigma_start : std::max(width_, height_) / 2.0;
  std::vector<int> winners(static_cast<std::size_t>(data.cols()));
  for (int epoch = 0; epoch < schedule.epochs; ++epoch) {
    const double fraction = schedule.epochs > 1 ? static_cast<double>(epoch) / (schedule.epochs - 1) : 1.0;
    const double sigma = decay(sigma0, schedule.sigma_end, fraction);
    const double two_sigma_sq = 2.0 * sigma * sigma;
    for (Eigen::Index s = 0; s < data.cols(); ++s) {
      winners[static_cast<std::size_t>(s)] = bmu(data.col(s).data());
    }
    // Sum of samples per winner and counts, then the neighbourhood-weighted mean per node.
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(nodes(), dim());
    Eigen::VectorXd counts = Eigen::VectorXd::Zero(nodes());
    for (Eigen::Index s = 0; s < data.cols(); ++s) {
      const int w = winners[static_cast<std::size_t>(s)];
      sums.row(w) += data.col(s).cast<double>().transpose();
      counts[w] += 1.0;
    }
    for (int node = 0; node < nodes(); ++node) {
      Eigen::RowVectorXd numerator = Eigen::RowVectorXd::Zero(dim());
      double denominator = 0.0;
      for (int w = 0; w < nodes(); ++w) {
        if (counts[w] == 0.0) {
          continue;
        }
        const double h = std::exp(-grid_distance_sq(node, w) / two_sigma_sq);
        numerator += h * sums.row(w);
        denominator += h * counts[w];
      }
      if (denominator > 0.0) {
        codebook_.row(node) = (numerator / denominator).cast<float>();
      }
    }
    if (on_epoch) on_epoch(epoch + 1, schedule.epochs);
  }
}

double Som::quantisation_error(const Eigen::MatrixXf& data) const {
  if (data.rows() != dim() || data.cols() < 1) {
    throw std::invalid_argument("Som::quantisation_error: data must be dim x N with N >= 1");
  }
  double total = 0.0;
  for (Eigen::Index s = 0; s < data.cols(); ++s) {
    const int w = bmu(data.col(s).data());
    total += (codebook_.row(w).transpose() - data.col(s)).cast<double>().norm();
  }
  return total / static_cast<double>(data.cols());
}

double Som::topographic_error(const Eigen::MatrixXf& data) const {
  if (data.rows() != dim() || data.cols() < 1) {
    throw std::invalid_argument("Som::topographic_error: data must be dim x N with N >= 1");
  }
  if (nodes() < 2) {
    return 0.0;
  }
  std::vector<float> dist(static_cast<std::size_t>(nodes()));
  std::vector<float> block_min(static_cast<std::size_t>(nodes() / kBlock));
  int errors = 0;
  for (Eigen::Index s = 0; s < data.cols(); ++s) {
    const float smallest =
        squared_distances(codebook_.data(), nodes(), dim(), data.col(s).data(), -1, false, dist.data(), block_min.data());
    const int first = first_index_of(dist.data(), block_min.data(), nodes(), smallest);
    int second = -1;
    for (int n = 0; n < nodes(); ++n) {
      if (n != first && (second < 0 || dist[static_cast<std::size_t>(n)] < dist[static_cast<std::size_t>(second)])) {
        second = n;
      }
    }
    const int dx = std::abs(first % width_ - second % width_);
    const int dy = std::abs(first / width_ - second / width_);
    if (std::max(dx, dy) > 1) {
      ++errors;
    }
  }
  return static_cast<double>(errors) / static_cast<double>(data.cols());
}

void Som::save(const std::filesystem::path& path, const SomMeta& meta) const {
  nlohmann::json j;
  j["format"] = kFormat;
  j["width"] = width_;
  j["height"] = height_;
  j["dim"] = dim();
  j["scenario"] = meta.scenario;
  j["seed"] = meta.seed;
  j["samples"] = meta.samples;
  j["quantisation_error"] = meta.quantisation_error;
  j["topographic_error"] = meta.topographic_error;
  j["training"] = {{"epochs", meta.training.epochs},         {"sigma_start", meta.training.sigma_start},
                   {"sigma_end", meta.training.sigma_end},   {"eta_start", meta.training.eta_start},
                   {"eta_end", meta.training.eta_end},       {"batch", meta.training.batch}};
  nlohmann::json rows = nlohmann::json::array();
  for (int node = 0; node < nodes(); ++node) {
    nlohmann::json row = nlohmann::json::array();
    for (int d = 0; d < dim(); ++d) {
      row.push_back(codebook_(node, d));
    }
    rows.push_back(std::move(row));
  }
  j["codebook"] = std::move(rows);
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) {
      throw SomFileError(path.string() + ": cannot write the map file");
    }
    out << j.dump(1) << '\n';
    if (!out) {
      throw SomFileError(path.string() + ": write failed");
    }
  }
  std::filesystem::rename(tmp, path);
}

Som Som::load(const std::filesystem::path& path, SomMeta* meta) {
  const std::string name = path.string();
  std::ifstream in(path);
  if (!in) {
    throw SomFileError(name + ": cannot open the map file");
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw SomFileError(name + ": not valid JSON (" + e.what() + ")");
  }
  const auto field = [&](const char* key) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(key)) {
      throw SomFileError(name + ": missing field '" + key + "'");
    }
    return j.at(key);
  };
  const auto positive_int = [&](const char* key) {
    const auto& v = field(key);
    if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > 100000) {
      throw SomFileError(name + ": field '" + key + "' must be a positive integer");
    }
    return v.get<int>();
  };
  if (!field("format").is_string() || field("format").get<std::string>() != kFormat) {
    throw SomFileError(name + ": field 'format' must be \"" + kFormat + "\"");
  }
  const int width = positive_int("width");
  const int height = positive_int("height");
  const int dim = positive_int("dim");
  const auto& rows = field("codebook");
  if (!rows.is_array() || rows.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw SomFileError(name + ": field 'codebook' must have width x height = " + std::to_string(width * height) +
                       " rows");
  }
  Som som(width, height, dim);
  for (std::size_t node = 0; node < rows.size(); ++node) {
    const auto& row = rows[node];
    if (!row.is_array() || row.size() != static_cast<std::size_t>(dim)) {
      throw SomFileError(name + ": codebook row " + std::to_string(node) + " must have " + std::to_string(dim) +
                         " numbers");
    }
    for (std::size_t d = 0; d < row.size(); ++d) {
      if (!row[d].is_number() || !std::isfinite(row[d].get<double>())) {
        throw SomFileError(name + ": codebook row " + std::to_string(node) + " entry " + std::to_string(d) +
                           " is not a finite number");
      }
      som.codebook_(static_cast<Eigen::Index>(node), static_cast<Eigen::Index>(d)) = row[d].get<float>();
    }
  }
  som.refresh_norms();
  if (meta != nullptr) {
    try {
      meta->scenario = field("scenario").get<std::string>();
      meta->seed = field("seed").get<std::uint64_t>();
      meta->samples = field("samples").get<int>();
      meta->quantisation_error = field("quantisation_error").get<double>();
      meta->topographic_error = field("topographic_error").get<double>();
      const auto& t = field("training");
      meta->training.epochs = t.at("epochs").get<int>();
      meta->training.sigma_start = t.at("sigma_start").get<double>();
      meta->training.sigma_end = t.at("sigma_end").get<double>();
      meta->training.eta_start = t.at("eta_start").get<double>();
      meta->training.eta_end = t.at("eta_end").get<double>();
      meta->training.batch = t.at("batch").get<bool>();
    } catch (const nlohmann::json::exception& e) {
      throw SomFileError(name + ": bad metadata (" + e.what() + ")");
    }
  }
  return som;
}

}  // namespace wmaze::learn
