// SparseBhm::predictBlock: the separable, tile-wise predictor (see its header comment). Kept apart
// from sparse_bhm.cpp because it is long; the cut-off decisions here must stay those of
// SparseBhm::predict (same factors from the same expressions, same product test).
#include <Eigen/Core>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "hilbert_explorer/config_check.h"
#include "hilbert_explorer/mapping/sparse_bhm.h"
#include "lattice.h"

namespace hilbert_explorer {
namespace {

using detail::kMaxNeighbourhoodSide;
using detail::latticeRange;

// Cells per tile side: large tiles share their kernel factors and prefix sums among more cells;
// the tables of a 64 x 64 tile (default config) fit in the L2 cache.
constexpr int kTile = 64;
// Table rows and per-row loops are padded to whole multiples of this many columns: 4 doubles or
// floats, or the float packet of a wider instruction set.
constexpr std::size_t kPad = std::max<std::size_t>(4, static_cast<std::size_t>(Eigen::internal::packet_traits<float>::size));

// Eigen maps of these arrays assume 16-byte alignment (whole packets from aligned starts).
using DVec = std::vector<double, Eigen::aligned_allocator<double>>;
using FVec = std::vector<float, Eigen::aligned_allocator<float>>;

// Per-thread scratch (predictBlock is const and may run on several threads at once); it grows to
// the largest tile once and is reused, so a call allocates nothing.
struct Scratch {
  std::vector<std::int32_t> i_lo, i_hi;      // per column: its hinge band
  DVec exs, ex2;              // [m][c]: x factors of column c, sorted descending; squared
  std::vector<std::int32_t> idx;             // [m][c]: their hinge column, relative to the window
  DVec ex_min, ex_max;        // [m]: over the tile's columns
  DVec ey;                    // [row][q]: y factor of hinge row j_lo[row] + q
  std::vector<std::int32_t> j_lo, j_hi;      // per row: its hinge band
  std::vector<int> lo, hi;                   // per row: its cells, relative to the tile's first column
  DVec w, v, reached;         // [j][i]: the tile's hinge window (mean, variance, has data)
  std::vector<std::int32_t> sat;             // [j][i]: summed-area table of "updated by the last update"
  std::vector<std::int32_t> sx0, sx1;        // per column: its band's columns in the table
  std::vector<std::size_t> jlo, jhi;         // per hinge row: the table columns cells read from it
  DVec P, PV, PR;             // [j][m][c]: prefix sums over sorted positions
  DVec E2;                    // [m][c]: prefix sums of squared x factors (prior variance)
  DVec a, av, ar, ae;         // per column: the current row's selected prefix sums
  DVec mean, var, rsum, psum;  // per column: the current row's sums
  FVec af;                     // per column: the probit-scaled logit of the current row
  FVec pf, vf, hf;             // per column: the outputs of the current row
  DVec zeros;                 // per column: 0 (the empty prefix)
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

template <class V>
void grow(V& v, std::size_t n) {
  if (v.size() < n) v.resize(n);
}

// mean += e p, var += e2 v over [lo, hi) (restrict parameters: the compiler vectorises these).
void addScaled(double* __restrict mean, double* __restrict var, const double* __restrict p,
               const double* __restrict v, double e, double e2, std::size_t lo, std::size_t hi) {
  for (std::size_t c = lo; c < hi; ++c) {
    mean[c] += e * p[c];
    var[c] += e2 * v[c];
  }
}

// As addScaled with (p1, v1) where ex * e >= cut (the exact test of predict()), else (p0, v0).
// The choice is a multiplication by exactly 1 or 0 (the sums are finite), so it is exact.
void addScaledSelected(double* __restrict mean, double* __restrict var, const double* __restrict ex,
                       const double* __restrict p0, const double* __restrict p1, const double* __restrict v0,
                       const double* __restrict v1, double e, double e2, double cut, std::size_t lo,
                       std::size_t hi) {
  for (std::size_t c = lo; c < hi; ++c) {
    const double keep = ex[c] * e >= cut ? 1.0 : 0.0;
    mean[c] += e * (keep * p1[c] + (1.0 - keep) * p0[c]);
    var[c] += e2 * (keep * v1[c] + (1.0 - keep) * v0[c]);
  }
}

// p = sigmoid(a) and H(p) over [lo, hi) (whole packets): with t = exp(-|a|) and u = 1 / (1 + t),
// p = u for a >= 0 and t u below; H = log(1 + t) + |a| t u, the log1p from log(q), q = fl(1 + t),
// corrected by the rounding of q (q - 1 is exact). One exp and one log per cell, no overflow for
// any a, written with Eigen's packet functions (4 floats per SSE instruction).
void sigmoidAndEntropy(const float* a_in, float* p_out, float* h_out, std::size_t lo, std::size_t hi) {
  namespace ei = Eigen::internal;
  using Packet = ei::packet_traits<float>::type;
  constexpr std::size_t kLanes = static_cast<std::size_t>(ei::packet_traits<float>::size);
  const Packet one = ei::pset1<Packet>(1.0f), zero = ei::pset1<Packet>(0.0f);
  for (std::size_t c = lo; c < hi; c += kLanes) {
    const Packet a = ei::ploadu<Packet>(a_in + c);
    const Packet abs_a = ei::pabs(a);
    const Packet t = ei::pexp(ei::pnegate(abs_a));
    const Packet q = ei::padd(one, t);
    const Packet u = ei::pdiv(one, q);
    const Packet tu = ei::pmul(t, u);
    ei::pstoreu(p_out + c, ei::pselect(ei::pcmp_lt(a, zero), tu, u));
    if (h_out != nullptr) {
      const Packet rounding = ei::pmul(ei::psub(t, ei::psub(q, one)), u);
      ei::pstoreu(h_out + c, ei::padd(ei::padd(ei::plog(q), rounding), ei::pmul(abs_a, tu)));
    }
  }
}

}  // namespace

void SparseBhm::predictBlock(const GridGeometry& grid, int col_begin, int row_begin, int width, int height, float* p,
                             float* variance, float* entropy, const std::pair<int, int>* spans,
                             std::uint8_t* last_update_only) const {
  requireField(width >= 0 && height >= 0, "SparseBhm::predictBlock width/height", ">= 0", std::min(width, height));
  if (width == 0 || height == 0) return;
  requirePositive("GridGeometry::resolution_m", grid.resolution_m);
  requireField(p != nullptr && variance != nullptr, "SparseBhm::predictBlock outputs", "non-null", 0);
  // The corner centres bound every centre (they are monotone in the indices).
  const double xs[2] = {grid.cellCentreX(col_begin), grid.cellCentreX(col_begin + width - 1)};
  const double ys[2] = {grid.cellCentreY(row_begin), grid.cellCentreY(row_begin + height - 1)};
  for (const double x : xs) {
    for (const double y : ys) requireInReach("predictBlock", x, y);
  }
  for (int tr = 0; tr < height; tr += kTile) {
    for (int tc = 0; tc < width; tc += kTile) {
      const std::size_t offset = static_cast<std::size_t>(tr) * static_cast<std::size_t>(width) + static_cast<std::size_t>(tc);
      predictTile(grid, col_begin + tc, row_begin + tr, std::min(kTile, width - tc), std::min(kTile, height - tr),
                  width, p + offset, variance + offset, entropy ? entropy + offset : nullptr,
                  spans ? spans + tr : nullptr, last_update_only ? last_update_only + offset : nullptr);
    }
  }
}

// The frame of one predictTile call: the tile (c0, r0, W x H cells, output row stride), its cells'
// columns [cmin, cmax) (wc of them), the hinge window [I0, I1] x [J0, J1] (Ww x Hw), the longest
// column band Kt, the padded table width ws and one table plane (Kt x ws).
struct SparseBhm::TileFrame {
  int c0 = 0, r0 = 0, W = 0, H = 0, stride = 0;
  int cmin = 0, cmax = 0, Kt = 0;
  std::size_t wc = 0, ws = 0, Ww = 0, Hw = 0, plane = 0;
  std::int32_t I0 = INT32_MAX, I1 = INT32_MIN, J0 = INT32_MAX, J1 = INT32_MIN;
};

void SparseBhm::predictTile(const GridGeometry& grid, int c0, int r0, int W, int H, int stride, float* p_out,
                            float* var_out, float* ent_out, const std::pair<int, int>* spans,
                            std::uint8_t* changed) const {
  // The steps below share the tile's frame (TileFrame); each says what it computes.
  TileFrame f{c0, r0, W, H, stride};
  if (!tileRows(f, spans)) return;
  Scratch& S = scratch();
  grow(S.j_lo, static_cast<std::size_t>(H));
  grow(S.j_hi, static_cast<std::size_t>(H));
  tileBands(f, grid);
  if (changed != nullptr && !tileChangedCells(f, grid, changed)) return;
  tileColumnFactors(f, grid);
  tileRowFactors(f, grid);
  tileHingeWindow(f);
  tilePrefixSums(f);
  tileCells(f, p_out, var_out, ent_out);
}

bool SparseBhm::tileRows(TileFrame& f, const std::pair<int, int>* spans) const {
  Scratch& S = scratch();
  const auto c0 = f.c0;
  const auto W = f.W;
  const auto H = f.H;
  auto& cmin = f.cmin;
  auto& cmax = f.cmax;
  // The tile's cells, row by row, relative to column c0; the columns any row uses: [cmin, cmax).
  grow(S.lo, static_cast<std::size_t>(H));
  grow(S.hi, static_cast<std::size_t>(H));
  cmin = W;
  cmax = 0;
  for (int k = 0; k < H; ++k) {
    int lo = 0, hi = W;
    if (spans != nullptr) {
      lo = std::max(0, spans[k].first - c0);
      hi = std::min(W, spans[k].second - c0);
    }
    if (hi < lo) hi = lo;
    S.lo[static_cast<std::size_t>(k)] = lo;
    S.hi[static_cast<std::size_t>(k)] = hi;
    if (hi > lo) {
      cmin = std::min(cmin, lo);
      cmax = std::max(cmax, hi);
    }
  }
  return cmax > cmin;
}

void SparseBhm::tileBands(TileFrame& f, const GridGeometry& grid) const {
  Scratch& S = scratch();
  const double s = config_.hinge_spacing_m;
  const double r_c = cutoff_radius_m_;
  const auto c0 = f.c0;
  const auto r0 = f.r0;
  const auto H = f.H;
  const auto cmin = f.cmin;
  const auto cmax = f.cmax;
  auto& Kt = f.Kt;
  auto& wc = f.wc;
  auto& I0 = f.I0;
  auto& I1 = f.I1;
  auto& J0 = f.J0;
  auto& J1 = f.J1;
  // Lattice bands of the columns [cmin, cmax) and of the rows with cells: the tile's hinge window
  // [J0, J1] x [I0, I1].
  const int Wc = cmax - cmin;  // table column c is tile column cmin + c
  wc = static_cast<std::size_t>(Wc);
  grow(S.i_lo, wc);
  grow(S.i_hi, wc);
  I0 = INT32_MAX, I1 = INT32_MIN, J0 = INT32_MAX, J1 = INT32_MIN, Kt = 0;
  for (int c = 0; c < Wc; ++c) {
    latticeRange(grid.cellCentreX(c0 + cmin + c), r_c, s, &S.i_lo[static_cast<std::size_t>(c)],
                 &S.i_hi[static_cast<std::size_t>(c)]);
    I0 = std::min(I0, S.i_lo[static_cast<std::size_t>(c)]);
    I1 = std::max(I1, S.i_hi[static_cast<std::size_t>(c)]);
    Kt = std::max(Kt, S.i_hi[static_cast<std::size_t>(c)] - S.i_lo[static_cast<std::size_t>(c)] + 1);
  }
  for (int k = 0; k < H; ++k) {
    if (S.hi[static_cast<std::size_t>(k)] <= S.lo[static_cast<std::size_t>(k)]) continue;
    latticeRange(grid.cellCentreY(r0 + k), r_c, s, &S.j_lo[static_cast<std::size_t>(k)], &S.j_hi[static_cast<std::size_t>(k)]);
    J0 = std::min(J0, S.j_lo[static_cast<std::size_t>(k)]);
    J1 = std::max(J1, S.j_hi[static_cast<std::size_t>(k)]);
  }
}

bool SparseBhm::tileChangedCells(TileFrame& f, const GridGeometry& grid, std::uint8_t* changed) const {
  Scratch& S = scratch();
  const std::int32_t B = config_.block_size_hinges;
  const auto W = f.W;
  const auto H = f.H;
  const auto stride = f.stride;
  auto& cmin = f.cmin;
  auto& cmax = f.cmax;
  const auto wc = f.wc;
  const auto I0 = f.I0;
  const auto I1 = f.I1;
  const auto J0 = f.J0;
  const auto J1 = f.J1;
  // Which cells read a hinge the last update solved for: a summed-area table of the window's
  // "updated in the last update" flags, one query per cell over its band. Each row then shrinks
  // to its first..last such cell (cells in between are computed but not flagged).
  const std::size_t sw = static_cast<std::size_t>(I1 - I0 + 2), sh = static_cast<std::size_t>(J1 - J0 + 2);
  grow(S.sat, sw * sh);
  std::fill(S.sat.begin(), S.sat.begin() + static_cast<std::ptrdiff_t>(sw), 0);
  for (std::int32_t j = J0; j <= J1; ++j) {
    const std::int32_t bj = floorDiv(j, B);
    std::int32_t* row = S.sat.data() + static_cast<std::size_t>(j - J0 + 1) * sw;
    const std::int32_t* above = row - sw;
    row[0] = 0;
    std::int32_t run = 0;
    for (std::int32_t i = I0; i <= I1;) {
      const std::int32_t bi = floorDiv(i, B);
      const std::int32_t end = std::min(I1, (bi + 1) * B - 1);
      const std::int32_t b = blocks_.find(bi, bj);
      for (std::int32_t ii = i; ii <= end; ++ii) {
        const bool updated =
            b >= 0 && scans_ > 0 && updated_in_[static_cast<std::size_t>(blocks_.slot(b, ii, j))] == scans_;
        run += updated ? 1 : 0;
        row[static_cast<std::size_t>(ii - I0 + 1)] = above[static_cast<std::size_t>(ii - I0 + 1)] + run;
      }
      i = end + 1;
    }
  }
  const int old_cmin = cmin;
  cmin = W;
  cmax = 0;
  // Per column, its band's bounds in the table (relative to the old cmin).
  grow(S.sx0, wc);
  grow(S.sx1, wc);
  for (std::size_t t = 0; t < wc; ++t) {
    S.sx0[t] = S.i_lo[t] - I0;
    S.sx1[t] = S.i_hi[t] - I0 + 1;
  }
  for (int k = 0; k < H; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    if (S.hi[kk] <= S.lo[kk]) continue;
    const std::int32_t* below = S.sat.data() + static_cast<std::size_t>(S.j_lo[kk] - J0) * sw;
    const std::int32_t* above = S.sat.data() + static_cast<std::size_t>(S.j_hi[kk] - J0 + 1) * sw;
    const std::int32_t* x0 = S.sx0.data() - old_cmin;
    const std::int32_t* x1 = S.sx1.data() - old_cmin;
    std::uint8_t* flags = changed + kk * static_cast<std::size_t>(stride);
    int first = S.hi[kk], last = S.lo[kk] - 1;
    for (int c = S.lo[kk]; c < S.hi[kk]; ++c) {
      const std::int32_t n = above[x1[c]] - below[x1[c]] - above[x0[c]] + below[x0[c]];
      flags[c] = n > 0 ? 1 : 0;
      if (n > 0) {
        first = std::min(first, c);
        last = c;
      }
    }
    S.lo[kk] = first;
    S.hi[kk] = std::max(first, last + 1);
    if (S.hi[kk] > S.lo[kk]) {
      cmin = std::min(cmin, S.lo[kk]);
      cmax = std::max(cmax, S.hi[kk]);
    }
  }
  if (cmax <= cmin) return false;
  tileBands(f, grid);
  return true;
}

void SparseBhm::tileColumnFactors(TileFrame& f, const GridGeometry& grid) const {
  Scratch& S = scratch();
  const double s = config_.hinge_spacing_m;
  const double g = config_.gamma;
  const auto c0 = f.c0;
  const auto cmin = f.cmin;
  const auto Kt = f.Kt;
  const auto wc = f.wc;
  const auto kt = static_cast<std::size_t>(f.Kt);
  auto& ws = f.ws;
  const auto I0 = f.I0;
  // 1. Columns: x factors exp(-g dx^2) from the expression predict() uses, sorted descending.
  //    Tables are ws >= Wc columns wide, a multiple of 4: the padding columns (factor 0, all sums
  //    0) let the per-cell loops run on whole SIMD packets from aligned starts.
  ws = (wc + kPad - 1) / kPad * kPad;
  grow(S.exs, kt * ws);
  grow(S.ex2, kt * ws);
  grow(S.idx, kt * ws);
  grow(S.ex_min, kt);
  grow(S.ex_max, kt);
  std::fill(S.ex_min.begin(), S.ex_min.begin() + Kt, 1.0);
  std::fill(S.ex_max.begin(), S.ex_max.begin() + Kt, 0.0);
  for (std::size_t c = 0; c < ws; ++c) {
    double ex[kMaxNeighbourhoodSide];
    std::int32_t ix[kMaxNeighbourhoodSide];
    int K = 0;
    std::int32_t first = 0;
    if (c < wc) {
      const double x = grid.cellCentreX(c0 + cmin + static_cast<int>(c));
      const std::int32_t i0 = S.i_lo[c], i1 = S.i_hi[c];
      first = i0 - I0;
      for (std::int32_t i = i0; i <= i1; ++i, ++K) {
        // Insertion sort, descending; the same value as predict()'s ex[i - i0].
        const double e = std::exp(-g * (x - i * s) * (x - i * s));
        int m = K;
        while (m > 0 && ex[m - 1] < e) {
          ex[m] = ex[m - 1];
          ix[m] = ix[m - 1];
          --m;
        }
        ex[m] = e;
        ix[m] = i - I0;
      }
    }
    for (int m = 0; m < Kt; ++m) {
      // Positions past the band read x factor 0: never above the cut-off, so never selected.
      const double e = m < K ? ex[m] : 0.0;
      const std::size_t at = static_cast<std::size_t>(m) * ws + c;
      S.exs[at] = e;
      S.ex2[at] = e * e;
      S.idx[at] = m < K ? ix[m] : first;
      if (c < wc) {
        S.ex_min[static_cast<std::size_t>(m)] = std::min(S.ex_min[static_cast<std::size_t>(m)], e);
        S.ex_max[static_cast<std::size_t>(m)] = std::max(S.ex_max[static_cast<std::size_t>(m)], e);
      }
    }
  }
}

void SparseBhm::tileRowFactors(const TileFrame& f, const GridGeometry& grid) const {
  Scratch& S = scratch();
  const double s = config_.hinge_spacing_m;
  const double g = config_.gamma;
  const auto r0 = f.r0;
  const auto H = f.H;
  const auto hh = static_cast<std::size_t>(f.H);
  // 2. Rows: y factors.
  grow(S.ey, hh * kMaxNeighbourhoodSide);
  for (int k = 0; k < H; ++k) {
    if (S.hi[static_cast<std::size_t>(k)] <= S.lo[static_cast<std::size_t>(k)]) continue;
    const double y = grid.cellCentreY(r0 + k);
    const std::int32_t j0 = S.j_lo[static_cast<std::size_t>(k)], j1 = S.j_hi[static_cast<std::size_t>(k)];
    for (std::int32_t j = j0; j <= j1; ++j) {
      S.ey[static_cast<std::size_t>(k) * kMaxNeighbourhoodSide + static_cast<std::size_t>(j - j0)] =
          std::exp(-g * (y - j * s) * (y - j * s));
    }
  }
}

void SparseBhm::tileHingeWindow(TileFrame& f) const {
  Scratch& S = scratch();
  const double prior_var = config_.prior_variance;
  const bool bias = config_.use_bias;
  const std::int32_t B = config_.block_size_hinges;
  auto& Ww = f.Ww;
  auto& Hw = f.Hw;
  const auto I0 = f.I0;
  const auto I1 = f.I1;
  const auto J0 = f.J0;
  const auto J1 = f.J1;
  // 3. The tile's hinge window [J0, J1] x [I0, I1], dense: mean, variance, whether data reached it.
  //    Hinges in unallocated blocks carry the prior (mean 0, prior variance), as in predict().
  Ww = static_cast<std::size_t>(I1 - I0 + 1);
  Hw = static_cast<std::size_t>(J1 - J0 + 1);
  grow(S.w, Ww * Hw);
  grow(S.v, Ww * Hw);
  if (bias) grow(S.reached, Ww * Hw);
  for (std::int32_t j = J0; j <= J1; ++j) {
    const std::int32_t bj = floorDiv(j, B);
    const std::size_t row = static_cast<std::size_t>(j - J0) * Ww;
    for (std::int32_t i = I0; i <= I1;) {
      const std::int32_t bi = floorDiv(i, B);
      const std::int32_t end = std::min(I1, (bi + 1) * B - 1);  // the rest of this block's row
      const std::int32_t b = blocks_.find(bi, bj);
      for (std::int32_t ii = i; ii <= end; ++ii) {
        const std::size_t at = row + static_cast<std::size_t>(ii - I0);
        if (b < 0) {
          S.w[at] = 0.0;
          S.v[at] = prior_var;
        } else {
          const std::size_t slot = static_cast<std::size_t>(blocks_.slot(b, ii, j));
          S.w[at] = means_[slot];
          S.v[at] = vars_[slot];
        }
        if (bias) S.reached[at] = S.v[at] < prior_var ? 1.0 : 0.0;
      }
      i = end + 1;
    }
  }
}

void SparseBhm::tilePrefixSums(TileFrame& f) const {
  Scratch& S = scratch();
  const bool bias = config_.use_bias;
  const auto H = f.H;
  const auto cmin = f.cmin;
  const auto kt = static_cast<std::size_t>(f.Kt);
  const auto ws = f.ws;
  const auto Ww = f.Ww;
  const auto Hw = f.Hw;
  auto& plane = f.plane;
  const auto J0 = f.J0;
  // 4. Prefix sums per (hinge row, sorted position, column): sum over the column's first m + 1
  //    hinges (by x factor) of ex * mean, ex^2 * variance (and, with the bias, of "has data").
  plane = kt * ws;
  grow(S.P, Hw * plane);
  grow(S.PV, Hw * plane);
  if (bias) {
    grow(S.PR, Hw * plane);
    grow(S.E2, plane);
  }
  // Only the columns some cell row reading hinge row jj needs (in whole packets, as section 5
  // reads them): the region's corners within the tile cost nothing.
  grow(S.jlo, Hw);
  grow(S.jhi, Hw);
  std::fill(S.jlo.begin(), S.jlo.begin() + static_cast<std::ptrdiff_t>(Hw), ws);
  std::fill(S.jhi.begin(), S.jhi.begin() + static_cast<std::ptrdiff_t>(Hw), std::size_t{0});
  for (int k = 0; k < H; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    if (S.hi[kk] <= S.lo[kk]) continue;
    const std::size_t lo = static_cast<std::size_t>(S.lo[kk] - cmin) / kPad * kPad;
    const std::size_t hi = (static_cast<std::size_t>(S.hi[kk] - cmin) + kPad - 1) / kPad * kPad;
    for (std::int32_t j = S.j_lo[kk]; j <= S.j_hi[kk]; ++j) {
      const auto jj = static_cast<std::size_t>(j - J0);
      S.jlo[jj] = std::min(S.jlo[jj], lo);
      S.jhi[jj] = std::max(S.jhi[jj], hi);
    }
  }
  for (std::size_t jj = 0; jj < Hw; ++jj) {
    const double* wrow = S.w.data() + jj * Ww;
    const double* vrow = S.v.data() + jj * Ww;
    double* Pj = S.P.data() + jj * plane;
    double* PVj = S.PV.data() + jj * plane;
    for (std::size_t c = S.jlo[jj]; c < S.jhi[jj]; ++c) {
      double am = 0.0, av = 0.0;
      for (std::size_t at = c; at < plane; at += ws) {  // position m at m * ws + c
        const auto i = static_cast<std::size_t>(S.idx[at]);
        am += S.exs[at] * wrow[i];
        av += S.ex2[at] * vrow[i];
        Pj[at] = am;
        PVj[at] = av;
      }
    }
    if (bias) {
      const double* rrow = S.reached.data() + jj * Ww;
      double* PRj = S.PR.data() + jj * plane;
      for (std::size_t c = S.jlo[jj]; c < S.jhi[jj]; ++c) {
        double ar = 0.0;
        for (std::size_t at = c; at < plane; at += ws) {
          ar += rrow[static_cast<std::size_t>(S.idx[at])];
          PRj[at] = ar;
        }
      }
    }
  }
  if (bias) {
    for (std::size_t c = 0; c < ws; ++c) {
      double ae = 0.0;
      for (std::size_t at = c; at < plane; at += ws) {
        ae += S.ex2[at];
        S.E2[at] = ae;
      }
    }
  }
}

void SparseBhm::tileCells(const TileFrame& f, float* p_out, float* var_out, float* ent_out) const {
  Scratch& S = scratch();
  const double cut = config_.kernel_cutoff;
  const double prior_var = config_.prior_variance;
  const bool bias = config_.use_bias;
  const auto H = f.H;
  const auto stride = f.stride;
  const auto cmin = f.cmin;
  const auto kt = static_cast<std::size_t>(f.Kt);
  const auto ws = f.ws;
  const auto plane = f.plane;
  const auto J0 = f.J0;
  // 5. Row by row: per hinge row, the y factor times the prefix sum of the hinges that pass the
  //    cut-off. In sorted order they are a prefix of the column's hinges; positions every column
  //    of the tile keeps (or drops) are decided once per row, the others per cell. Each row runs
  //    over its cells rounded out to whole packets ([plo, phi) within the padded tables);
  //    the extra cells are computed from finite table values and never written out.
  for (auto* v : {&S.mean, &S.var, &S.a, &S.av, &S.ar, &S.ae, &S.rsum, &S.psum}) grow(*v, ws);
  for (auto* v : {&S.af, &S.pf, &S.vf, &S.hf}) grow(*v, ws);
  if (S.zeros.size() < ws) S.zeros.assign(ws, 0.0);
  using ArrD = Eigen::Array<double, Eigen::Dynamic, 1>;
  using ArrF = Eigen::Array<float, Eigen::Dynamic, 1>;
  using MapD = Eigen::Map<ArrD, Eigen::Aligned16>;
  using CMapD = Eigen::Map<const ArrD, Eigen::Aligned16>;
  using MapF = Eigen::Map<ArrF, Eigen::Aligned16>;
  for (int k = 0; k < H; ++k) {
    const int lo = S.lo[static_cast<std::size_t>(k)] - cmin, hi = S.hi[static_cast<std::size_t>(k)] - cmin;
    if (hi <= lo) continue;
    const auto plo = static_cast<std::size_t>(lo) / kPad * kPad;
    const auto phi = (static_cast<std::size_t>(hi) + kPad - 1) / kPad * kPad;
    const auto n = static_cast<Eigen::Index>(phi - plo);
    MapD mean(S.mean.data() + plo, n), var(S.var.data() + plo, n);
    mean.setZero();
    var.setZero();
    if (bias) {
      std::fill(S.rsum.begin() + static_cast<std::ptrdiff_t>(plo), S.rsum.begin() + static_cast<std::ptrdiff_t>(phi), 0.0);
      std::fill(S.psum.begin() + static_cast<std::ptrdiff_t>(plo), S.psum.begin() + static_cast<std::ptrdiff_t>(phi), 0.0);
    }
    const std::int32_t j0 = S.j_lo[static_cast<std::size_t>(k)], j1 = S.j_hi[static_cast<std::size_t>(k)];
    for (std::int32_t j = j0; j <= j1; ++j) {
      const double e = S.ey[static_cast<std::size_t>(k) * kMaxNeighbourhoodSide + static_cast<std::size_t>(j - j0)];
      if (e < cut) continue;  // as predict(): no hinge of this row passes
      // Positions [0, k_all) pass for every column, [k_any, Kt) for none; fl(ex * e) is monotone
      // in ex, so the tile's extremes decide them exactly.
      std::size_t k_all = 0, k_any;
      while (k_all < kt && S.ex_min[k_all] * e >= cut) ++k_all;
      k_any = k_all;
      while (k_any < kt && S.ex_max[k_any] * e >= cut) ++k_any;
      if (k_any == 0) continue;
      const std::size_t jj = static_cast<std::size_t>(j - J0);
      const double* Pj = S.P.data() + jj * plane;
      const double* PVj = S.PV.data() + jj * plane;
      const double e2 = e * e;
      const double* p0_ptr = k_all > 0 ? Pj + (k_all - 1) * ws : S.zeros.data();
      const double* v0_ptr = k_all > 0 ? PVj + (k_all - 1) * ws : S.zeros.data();
      const CMapD p0(p0_ptr + plo, n), v0(v0_ptr + plo, n);
      if (!bias && k_any <= k_all + 1) {
        // The common case: at most one position decided per cell, by the exact test of
        // predict(): phi = ex * ey, kept if phi >= cut. Plain loops (SSE2 by the compiler); the
        // choice is a multiplication by exactly 1 or 0, so it selects bit for bit.
        if (k_any == k_all) {
          addScaled(S.mean.data(), S.var.data(), p0_ptr, v0_ptr, e, e2, plo, phi);
        } else {
          addScaledSelected(S.mean.data(), S.var.data(), S.exs.data() + k_all * ws, p0_ptr, Pj + k_all * ws, v0_ptr,
                            PVj + k_all * ws, e, e2, cut, plo, phi);
        }
        continue;
      }
      // The general case: walk the undecided positions; the last one kept selects the prefix.
      MapD a(S.a.data() + plo, n), av(S.av.data() + plo, n);
      a = p0;
      av = v0;
      const double* PRj = bias ? S.PR.data() + jj * plane : nullptr;
      MapD ar(S.ar.data() + plo, n), ae(S.ae.data() + plo, n);
      if (bias) {
        ar = CMapD(k_all > 0 ? PRj + (k_all - 1) * ws + plo : S.zeros.data() + plo, n);
        ae = CMapD(k_all > 0 ? S.E2.data() + (k_all - 1) * ws + plo : S.zeros.data() + plo, n);
      }
      for (std::size_t m = k_all; m < k_any; ++m) {
        const CMapD ex(S.exs.data() + m * ws + plo, n);
        a = (ex * e >= cut).select(CMapD(Pj + m * ws + plo, n), a);
        av = (ex * e >= cut).select(CMapD(PVj + m * ws + plo, n), av);
        if (bias) {
          ar = (ex * e >= cut).select(CMapD(PRj + m * ws + plo, n), ar);
          ae = (ex * e >= cut).select(CMapD(S.E2.data() + m * ws + plo, n), ae);
        }
      }
      mean += e * a;
      var += e2 * av;
      if (bias) {
        MapD(S.rsum.data() + plo, n) += ar;
        MapD(S.psum.data() + plo, n) += e2 * ae;
      }
    }

    // 6. Probit-scaled logit (double), then p and H in float, the precision they are stored in.
    if (bias) {
      mean += bias_mean_;
      var += bias_var_;
    }
    MapF(S.af.data() + plo, n) = (mean / (1.0 + (kPi / 8.0) * var).sqrt()).cast<float>();
    MapF(S.vf.data() + plo, n) = var.cast<float>();
    sigmoidAndEntropy(S.af.data(), S.pf.data(), ent_out != nullptr ? S.hf.data() : nullptr, plo, phi);
    if (bias) {
      // No hinge with data within reach: the prior predictive, exactly as predict().
      for (int c = lo; c < hi; ++c) {
        const auto cc = static_cast<std::size_t>(c);
        if (S.rsum[cc] > 0.0) continue;
        S.pf[cc] = 0.5f;
        S.vf[cc] = static_cast<float>(prior_var + prior_var * S.psum[cc]);
        S.hf[cc] = static_cast<float>(binaryEntropy(0.5));
      }
    }
    const std::size_t out = static_cast<std::size_t>(k) * static_cast<std::size_t>(stride) + static_cast<std::size_t>(cmin);
    std::copy(S.pf.begin() + lo, S.pf.begin() + hi, p_out + out + static_cast<std::size_t>(lo));
    std::copy(S.vf.begin() + lo, S.vf.begin() + hi, var_out + out + static_cast<std::size_t>(lo));
    if (ent_out != nullptr) std::copy(S.hf.begin() + lo, S.hf.begin() + hi, ent_out + out + static_cast<std::size_t>(lo));
  }
}

}  // namespace hilbert_explorer
