#include "hilbert_explorer/mapping/sparse_bhm.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "hilbert_explorer/config_check.h"
#include "hilbert_explorer/io/atomic_file.h"
#include "lattice.h"

namespace hilbert_explorer {
namespace {

using detail::kMaxNeighbourhoodSide;
using detail::latticeRange;

double sigmoid(double a) { return 1.0 / (1.0 + std::exp(-a)); }

// Jaakkola-Jordan lambda(xi) = (sigmoid(xi) - 1/2) / (2 xi) = tanh(xi / 2) / (4 xi); even in xi,
// with the limit 1/8 - xi^2/96 near 0 (avoids 0/0).
double jjLambda(double xi) {
  xi = std::abs(xi);
  if (xi < 1e-4) return 0.125 - xi * xi / 96.0;
  return std::tanh(0.5 * xi) / (4.0 * xi);
}

// FNV-1a 64-bit over a byte range: detects truncation and corruption of saved maps.
std::uint64_t fnv1a(const char* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  for (std::size_t k = 0; k < n; ++k) {
    h ^= static_cast<unsigned char>(data[k]);
    h *= 1099511628211ull;
  }
  return h;
}

constexpr char kMagic[8] = {'H', 'E', 'B', 'H', 'M', 'A', 'P', '\n'};

class Writer {
 public:
  template <typename T>
  void put(const T& v) {
    const char* p = reinterpret_cast<const char*>(&v);
    buf_.insert(buf_.end(), p, p + sizeof(T));
  }
  template <typename T>
  void putArray(const std::vector<T>& v) {
    const char* p = reinterpret_cast<const char*>(v.data());
    buf_.insert(buf_.end(), p, p + v.size() * sizeof(T));
  }
  std::vector<char>& bytes() { return buf_; }

 private:
  std::vector<char> buf_;
};

class Reader {
 public:
  Reader(const std::vector<char>& buf, std::size_t end, const std::string& path)
      : buf_(buf), end_(end), path_(path) {}
  template <typename T>
  T get() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, buf_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <typename T>
  void getArray(std::vector<T>* v, std::size_t n) {
    if (n > (end_ - pos_) / sizeof(T)) fail("truncated (array of " + std::to_string(n) + ")");
    v->resize(n);
    // An empty vector's data() may be null, and memcpy from or to null is undefined even for 0 bytes.
    if (n > 0) std::memcpy(v->data(), buf_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  std::size_t pos() const { return pos_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("SparseBhm::load: '" + path_ + "' is " + what);
  }

 private:
  void need(std::size_t n) const {
    if (end_ - pos_ < n) fail("truncated");
  }
  const std::vector<char>& buf_;
  std::size_t end_;
  std::size_t pos_ = 0;
  const std::string& path_;
};

}  // namespace

double binaryEntropy(double p) {
  if (p <= 0.0 || p >= 1.0) return 0.0;
  return -p * std::log(p) - (1.0 - p) * std::log1p(-p);
}

double SparseBhm::Config::cutoffRadius() const { return std::sqrt(-std::log(kernel_cutoff) / gamma); }

void SparseBhm::Config::validate() const {
  requirePositive("SparseBhm::Config::hinge_spacing_m", hinge_spacing_m);
  requirePositive("SparseBhm::Config::gamma", gamma);
  requireField(kernel_cutoff > 0.0 && kernel_cutoff < 1.0, "SparseBhm::Config::kernel_cutoff", "in (0, 1)",
               kernel_cutoff);
  requireField(prior_variance >= kMinWeightVariance && prior_variance <= kMaxWeightVariance,
               "SparseBhm::Config::prior_variance", "in [1e-100, 1e100]", prior_variance);
  requireField(em_iterations >= 1, "SparseBhm::Config::em_iterations", ">= 1", em_iterations);
  requireField(cg_max_iterations >= 1, "SparseBhm::Config::cg_max_iterations", ">= 1", cg_max_iterations);
  requireField(cg_relative_tolerance > 0.0 && cg_relative_tolerance < 1.0,
               "SparseBhm::Config::cg_relative_tolerance", "in (0, 1)", cg_relative_tolerance);
  requireField(block_size_hinges >= 1 && block_size_hinges <= 1024, "SparseBhm::Config::block_size_hinges",
               "in [1, 1024]", block_size_hinges);
  const double r = cutoffRadius();
  // Every point must reach at least one hinge, or it would be silently ignored.
  requireField(r >= 0.5 * std::sqrt(2.0) * hinge_spacing_m, "SparseBhm::Config::kernel_cutoff",
               "small enough that the kernel radius sqrt(-ln(cutoff)/gamma) reaches half a lattice diagonal "
               "(raise it, lower gamma or shrink hinge_spacing_m)",
               kernel_cutoff);
  requireField(2.0 * r / hinge_spacing_m + 2.0 <= kMaxNeighbourhoodSide, "SparseBhm::Config::gamma",
               "large enough that a kernel spans at most 62 lattice steps (raise gamma or kernel_cutoff)", gamma);
}

SparseBhm::SparseBhm() : SparseBhm(Config()) {}

SparseBhm::SparseBhm(const Config& config) : config_(config) {
  config_.validate();
  cutoff_radius_m_ = config_.cutoffRadius();
  blocks_ = BlockIndex(config_.block_size_hinges);
  bias_var_ = config_.use_bias ? config_.prior_variance : 0.0;
}

std::int64_t SparseBhm::findSlot(const HingeIndex& h) const { return blocks_.findSlot(h.i, h.j); }

std::int64_t SparseBhm::slotOf(const HingeIndex& h, bool allocate) {
  const std::int32_t B = config_.block_size_hinges;
  const std::int32_t bi = floorDiv(h.i, B), bj = floorDiv(h.j, B);
  std::int32_t block = blocks_.find(bi, bj);
  if (block < 0) {
    if (!allocate) return -1;
    block = blocks_.findOrAdd(bi, bj, nullptr);
    const std::size_t area = static_cast<std::size_t>(blocks_.blockArea());
    means_.resize(means_.size() + area, 0.0);
    vars_.resize(vars_.size() + area, config_.prior_variance);
    updated_in_.resize(updated_in_.size() + area, 0);
    local_of_slot_.resize(local_of_slot_.size() + area, -1);
  }
  return blocks_.slot(block, h.i, h.j);
}

HingeIndex SparseBhm::nearestHinge(double x_m, double y_m) const {
  requireInReach("nearestHinge", x_m, y_m);
  return {static_cast<std::int32_t>(std::lround(x_m / config_.hinge_spacing_m)),
          static_cast<std::int32_t>(std::lround(y_m / config_.hinge_spacing_m))};
}

Point2 SparseBhm::hingePosition(const HingeIndex& h) const {
  return {h.i * config_.hinge_spacing_m, h.j * config_.hinge_spacing_m};
}

SparseBhm::UpdateStats SparseBhm::update(const std::vector<LabelledPoint>& points) {
  return updateImpl(points, nullptr, false);
}

SparseBhm::UpdateStats SparseBhm::updateAllHinges(const std::vector<LabelledPoint>& points) {
  return updateImpl(points, nullptr, true);
}

SparseBhm::UpdateStats SparseBhm::update(const std::vector<LabelledPoint>& points,
                                         const std::function<bool(const HingeIndex&)>& is_selected) {
  return updateImpl(points, &is_selected, false);
}

SparseBhm::UpdateStats SparseBhm::updateImpl(const std::vector<LabelledPoint>& points,
                                             const std::function<bool(const HingeIndex&)>* is_selected,
                                             bool all_hinges) {
  const double limit = maxAbsCoordinateM();
  for (std::size_t n = 0; n < points.size(); ++n) {
    if (!std::isfinite(points[n].x_m) || !std::isfinite(points[n].y_m)) {
      throw std::invalid_argument("SparseBhm::update: training point " + std::to_string(n) +
                                  " has a non-finite coordinate");
    }
    if (std::abs(points[n].x_m) > limit || std::abs(points[n].y_m) > limit) {
      throw std::invalid_argument("SparseBhm::update: training point " + std::to_string(n) + " (" +
                                  std::to_string(points[n].x_m) + ", " + std::to_string(points[n].y_m) +
                                  ") is beyond the lattice's reach of +-" + std::to_string(limit) + " m");
    }
  }
  UpdateStats stats;
  if (points.empty()) {
    ++scans_;
    return stats;
  }
  // The scratch index must be reset on every exit, also when the selection predicate or an
  // allocation throws half-way: stale entries would alias hinges in later updates.
  struct ScratchReset {
    std::vector<std::int32_t>& local_of_slot;
    std::vector<std::int64_t>& active;
    std::vector<std::int64_t>& rejected;
    ~ScratchReset() {
      for (const std::int64_t slot : active) local_of_slot[static_cast<std::size_t>(slot)] = -1;
      for (const std::int64_t slot : rejected) local_of_slot[static_cast<std::size_t>(slot)] = -1;
      active.clear();
      rejected.clear();
    }
  };

  active_slots_.clear();
  rejected_slots_.clear();
  const ScratchReset reset_scratch{local_of_slot_, active_slots_, rejected_slots_};
  buildFeatureRows(points, is_selected, all_hinges);
  const std::size_t N = points.size();
  // 2. Prior = current posterior (held fixed for the whole scan). The bias, if used, is the last
  //    unknown and has feature 1 on every row.
  const std::size_t K = active_slots_.size();
  const bool bias = config_.use_bias;
  const std::size_t M = K + (bias ? 1 : 0);
  stats.points = N;
  stats.active_hinges = M;
  const auto nnz = static_cast<std::size_t>(row_ptr_[N]);
  stats.feature_nnz = nnz;
  m0_.resize(M);
  s0_.resize(M);
  for (std::size_t k = 0; k < K; ++k) {
    m0_[k] = means_[active_slots_[k]];
    s0_[k] = vars_[active_slots_[k]];
  }
  if (bias) {
    m0_[K] = bias_mean_;
    s0_[K] = bias_var_;
  }
  mu_ = m0_;
  s_post_ = s0_;

  transposeFeatureRows();
  row_t_.resize(N);
  xi_lambda_.resize(N);
  for (int em = 0; em < config_.em_iterations; ++em) emIteration(stats);

  // 6. Write the posterior back (the scratch index is reset by reset_scratch).
  for (std::size_t k = 0; k < K; ++k) {
    means_[active_slots_[k]] = mu_[k];
    vars_[active_slots_[k]] = s_post_[k];
    updated_in_[active_slots_[k]] = scans_ + 1;  // this update's number (scans_ after it)
  }
  if (bias) {
    bias_mean_ = mu_[K];
    bias_var_ = s_post_[K];
  }
  ++scans_;
  return stats;
}

void SparseBhm::buildFeatureRows(const std::vector<LabelledPoint>& points, const std::function<bool(const HingeIndex&)>* is_selected,
                                 bool all_hinges) {
  // 1. Sparse feature rows over the active (selected) hinges; unselected hinges become a fixed
  //    offset (mean and variance of their part of the logit). The selection predicate is asked
  //    once per hinge (its answer is kept in local_of_slot_: >= 0 active, kRejected not
  //    selected), and block lookups go through a small cache: no hash lookup or std::function
  //    call per non-zero.
  constexpr std::int32_t kRejected = -2;
  const double s = config_.hinge_spacing_m, g = config_.gamma, cut = config_.kernel_cutoff;
  const std::int32_t B = config_.block_size_hinges;
  const std::size_t N = points.size();
  row_ptr_.assign(1, 0);
  offset_mean_.assign(N, 0.0);
  offset_var_.assign(N, 0.0);
  labels_.resize(N);
  if (all_hinges) {
    for (std::size_t slot = 0; slot < means_.size(); ++slot) {
      local_of_slot_[slot] = static_cast<std::int32_t>(active_slots_.size());
      active_slots_.push_back(static_cast<std::int64_t>(slot));
    }
  }
  // Direct-mapped cache of block numbers (allocated blocks only: numbers never change).
  struct CachedBlock {
    std::uint64_t key = 0;
    std::int32_t block = -1;
  };
  std::array<CachedBlock, 64> cache{};
  const auto blockOf = [&](std::int32_t bi, std::int32_t bj) {
    const std::uint64_t key = BlockIndex::key(bi, bj);
    CachedBlock& e = cache[static_cast<std::size_t>((static_cast<std::uint32_t>(bi) * 7u + static_cast<std::uint32_t>(bj)) & 63u)];
    if (e.block >= 0 && e.key == key) return e.block;
    const std::int32_t b = blocks_.find(bi, bj);
    if (b >= 0) e = {key, b};
    return b;
  };
  std::array<double, kMaxNeighbourhoodSide> ex{};
  std::array<std::int32_t, kMaxNeighbourhoodSide> bi_of{}, li_of{}, row_block{};
  const std::int64_t area = blocks_.blockArea();
  // Non-zeros are written by index into arrays grown to an upper bound (no push_back per entry).
  std::size_t written = 0;
  const auto band = static_cast<std::size_t>(2.0 * cutoff_radius_m_ / s + 2.0);
  const std::size_t bound = N * band * band;
  if (col_.size() < bound) {
    col_.resize(bound);
    val_.resize(bound);
  }
  row_ptr_.resize(N + 1);
  for (std::size_t n = 0; n < N; ++n) {
    const double x = points[n].x_m, y = points[n].y_m;
    labels_[n] = points[n].occupied ? 1.0 : 0.0;
    std::int32_t i0, i1, j0, j1;
    latticeRange(x, cutoff_radius_m_, s, &i0, &i1);
    latticeRange(y, cutoff_radius_m_, s, &j0, &j1);
    for (std::int32_t i = i0; i <= i1; ++i) {
      ex[i - i0] = std::exp(-g * (x - i * s) * (x - i * s));
      bi_of[i - i0] = floorDiv(i, B);
      li_of[i - i0] = i - bi_of[i - i0] * B;
    }
    const std::int32_t bi_lo = bi_of[0];
    const std::int32_t nbi = bi_of[i1 - i0] - bi_lo + 1;
    std::int32_t cached_bj = 0;
    bool row_blocks_valid = false;
    for (std::int32_t j = j0; j <= j1; ++j) {
      const double ey = std::exp(-g * (y - j * s) * (y - j * s));
      if (ey < cut) continue;
      const std::int32_t bj = floorDiv(j, B), lj = j - bj * B;
      if (!row_blocks_valid || bj != cached_bj) {  // the point's blocks in this block row, once
        for (std::int32_t k = 0; k < nbi; ++k) row_block[static_cast<std::size_t>(k)] = blockOf(bi_lo + k, bj);
        cached_bj = bj;
        row_blocks_valid = true;
      }
      for (std::int32_t i = i0; i <= i1; ++i) {
        const double phi = ex[i - i0] * ey;
        if (phi < cut) continue;
        std::int32_t& block = row_block[static_cast<std::size_t>(bi_of[i - i0] - bi_lo)];
        std::int64_t slot = block < 0 ? -1 : block * area + li_of[i - i0] + static_cast<std::int64_t>(lj) * B;
        std::int32_t local = slot < 0 ? -1 : local_of_slot_[static_cast<std::size_t>(slot)];
        if (local == -1) {  // first sight of this hinge in this update
          const bool selected = is_selected == nullptr || (*is_selected)(HingeIndex{i, j});
          if (selected && slot < 0) {
            slot = slotOf(HingeIndex{i, j}, true);
            block = static_cast<std::int32_t>(slot / area);  // allocated now: later hinges find it
          }
          if (slot >= 0) {
            local = selected ? static_cast<std::int32_t>(active_slots_.size()) : kRejected;
            local_of_slot_[static_cast<std::size_t>(slot)] = local;
            (selected ? active_slots_ : rejected_slots_).push_back(slot);
          }
        }
        if (local >= 0) {
          col_[written] = local;
          val_[written] = phi;
          ++written;
        } else {  // not selected: a fixed offset (the prior where no block holds the hinge)
          offset_mean_[n] += phi * (slot >= 0 ? means_[static_cast<std::size_t>(slot)] : 0.0);
          offset_var_[n] += phi * phi * (slot >= 0 ? vars_[static_cast<std::size_t>(slot)] : config_.prior_variance);
        }
      }
    }
    row_ptr_[n + 1] = static_cast<std::int32_t>(written);
  }

}

void SparseBhm::transposeFeatureRows() {
  const std::size_t K = active_slots_.size(), N = labels_.size();
  const auto nnz = static_cast<std::size_t>(row_ptr_[N]);
  // The transpose of Phi (CSC: per active hinge its points, in point order), so that Phi^T t is a
  // gather per hinge instead of a scatter per non-zero (whose store-to-load chains dominated the
  // update). Adding in point order keeps every sum bit-identical to the scatter.
  col_ptr_.assign(K + 1, 0);
  for (std::size_t e = 0; e < nnz; ++e) ++col_ptr_[static_cast<std::size_t>(col_[e]) + 1];
  for (std::size_t k = 0; k < K; ++k) col_ptr_[k + 1] += col_ptr_[k];
  row_of_.resize(nnz);
  val_t_.resize(nnz);
  fill_.assign(col_ptr_.begin(), col_ptr_.end() - 1);
  for (std::size_t n = 0; n < N; ++n) {
    for (std::int32_t e = row_ptr_[n]; e < row_ptr_[n + 1]; ++e) {
      const auto at = static_cast<std::size_t>(fill_[static_cast<std::size_t>(col_[e])]++);
      row_of_[at] = static_cast<std::int32_t>(n);
      val_t_[at] = val_[e];
    }
  }
}

void SparseBhm::phiTransposeTimes(const std::vector<double>& t, std::vector<double>& out) const {
  // out[k] = init[k] + sum over hinge k's points n of val * t[n] (Phi^T t), for the K hinges.
  const std::size_t K = active_slots_.size();
  for (std::size_t k = 0; k < K; ++k) {
    double acc = out[k];
    for (std::int32_t e = col_ptr_[k]; e < col_ptr_[k + 1]; ++e) acc += val_t_[e] * t[row_of_[e]];
    out[k] = acc;
  }
}

void SparseBhm::phiTimes(const std::vector<double>& v, std::vector<double>& out) const {
  // Phi v over the active unknowns (bias included), length N.
  const std::size_t K = active_slots_.size(), N = labels_.size();
  const bool bias = config_.use_bias;
  out.resize(N);
  for (std::size_t n = 0; n < N; ++n) {
    double acc = bias ? v[K] : 0.0;
    for (std::int32_t e = row_ptr_[n]; e < row_ptr_[n + 1]; ++e) acc += val_[e] * v[col_[e]];
    out[n] = acc;
  }
}

void SparseBhm::applyPrecision(const std::vector<double>& v, std::vector<double>& out, bool phi_v_known) {
  // P v; `phi_v_known`: phi_p_ already holds Phi v.
  const std::size_t K = active_slots_.size(), N = labels_.size();
  const bool bias = config_.use_bias;
  const std::size_t M = K + (bias ? 1 : 0);
  const std::vector<double>& lambda = xi_lambda_;
  if (!phi_v_known) phiTimes(v, phi_p_);
  out.resize(M);
  for (std::size_t k = 0; k < M; ++k) out[k] = v[k] / s0_[k];
  for (std::size_t n = 0; n < N; ++n) row_t_[n] = 2.0 * lambda[n] * phi_p_[n];
  phiTransposeTimes(row_t_, out);
  if (bias) {
    for (std::size_t n = 0; n < N; ++n) out[K] += row_t_[n];
  }
}

void SparseBhm::emIteration(UpdateStats& stats) {
  const std::size_t K = active_slots_.size(), N = labels_.size();
  const bool bias = config_.use_bias;
  const std::size_t M = K + (bias ? 1 : 0);
  std::vector<double>& lambda = xi_lambda_;
  // 3. xi from the current posterior: xi^2 = phi^T (S + mu mu^T) phi, including the offset.
  //    The same pass gives Phi mu (summed like phiTimes), the first product of the CG below.
  phi_p_.resize(N);
  for (std::size_t n = 0; n < N; ++n) {
    double a = offset_mean_[n] + (bias ? mu_[K] : 0.0);
    double v = offset_var_[n] + (bias ? s_post_[K] : 0.0);
    double phi_mu = bias ? mu_[K] : 0.0;
    for (std::int32_t e = row_ptr_[n]; e < row_ptr_[n + 1]; ++e) {
      const double t = val_[e] * mu_[col_[e]];
      a += t;
      phi_mu += t;
      v += val_[e] * val_[e] * s_post_[col_[e]];
    }
    phi_p_[n] = phi_mu;
    lambda[n] = jjLambda(std::sqrt(v + a * a));
  }
  // 4. Precision diagonal and right-hand side of P mu = S0^-1 mu0 + Phi^T (y - 1/2 - 2 lambda off).
  prec_.resize(M);
  rhs_.resize(M);
  for (std::size_t k = 0; k < M; ++k) {
    prec_[k] = 1.0 / s0_[k];
    rhs_[k] = m0_[k] / s0_[k];
  }
  for (std::size_t n = 0; n < N; ++n) row_t_[n] = labels_[n] - 0.5 - 2.0 * lambda[n] * offset_mean_[n];
  for (std::size_t k = 0; k < K; ++k) {
    double pk = prec_[k];
    for (std::int32_t e = col_ptr_[k]; e < col_ptr_[k + 1]; ++e) {
      pk += 2.0 * lambda[static_cast<std::size_t>(row_of_[e])] * val_t_[e] * val_t_[e];
    }
    prec_[k] = pk;
  }
  phiTransposeTimes(row_t_, rhs_);
  if (bias) {
    for (std::size_t n = 0; n < N; ++n) {
      prec_[K] += 2.0 * lambda[n];
      rhs_[K] += row_t_[n];
    }
  }
  solveCg(stats);
  s_post_.swap(s_new_);
}

void SparseBhm::solveCg(UpdateStats& stats) {
  // 5. Jacobi-preconditioned CG on the coupled system, warm-started at the current mean.
  const std::size_t M = active_slots_.size() + (config_.use_bias ? 1 : 0);
  // The new variances 1 / P_kk are also the Jacobi preconditioner.
  s_new_.resize(M);
  for (std::size_t k = 0; k < M; ++k) s_new_[k] = 1.0 / prec_[k];
  applyPrecision(mu_, ap_, /*phi_v_known=*/true);
  r_.resize(M);
  double bnorm2 = 0.0, rnorm2 = 0.0;
  for (std::size_t k = 0; k < M; ++k) {
    r_[k] = rhs_[k] - ap_[k];
    bnorm2 += rhs_[k] * rhs_[k];
    rnorm2 += r_[k] * r_[k];
  }
  std::vector<double>& z = z_;
  z.resize(M);
  p_.resize(M);
  double rz = 0.0;
  for (std::size_t k = 0; k < M; ++k) {
    z[k] = r_[k] * s_new_[k];
    p_[k] = z[k];
    rz += r_[k] * z[k];
  }
  const double tol2 = config_.cg_relative_tolerance * config_.cg_relative_tolerance * bnorm2;
  int it = 0;
  while (it < config_.cg_max_iterations && rnorm2 > tol2) {
    applyPrecision(p_, ap_, false);
    double pap = 0.0;
    for (std::size_t k = 0; k < M; ++k) pap += p_[k] * ap_[k];
    if (!(pap > 0.0)) break;  // P is SPD; a non-positive curvature means we are at round-off
    const double alpha = rz / pap;
    double rz_new = 0.0;
    rnorm2 = 0.0;
    for (std::size_t k = 0; k < M; ++k) {
      mu_[k] += alpha * p_[k];
      r_[k] -= alpha * ap_[k];
      z[k] = r_[k] * s_new_[k];
      rz_new += r_[k] * z[k];
      rnorm2 += r_[k] * r_[k];
    }
    const double beta = rz_new / rz;
    rz = rz_new;
    for (std::size_t k = 0; k < M; ++k) p_[k] = z[k] + beta * p_[k];
    ++it;
  }
  stats.cg_iterations += it;
  if (it == config_.cg_max_iterations && rnorm2 > tol2) ++stats.cg_capped;
  stats.cg_relative_residual = bnorm2 > 0.0 ? std::sqrt(rnorm2 / bnorm2) : 0.0;
}

double SparseBhm::maxAbsCoordinateM() const {
  // Lattice indices (and block arithmetic on them) must fit in int32 with room to spare.
  return config_.hinge_spacing_m * static_cast<double>(1 << 29);
}

void SparseBhm::requireInReach(const char* who, double x, double y) const {
  if (!(std::abs(x) <= maxAbsCoordinateM()) || !(std::abs(y) <= maxAbsCoordinateM())) {
    throw std::invalid_argument(std::string("SparseBhm::") + who + ": point (" + std::to_string(x) + ", " +
                                std::to_string(y) + ") is non-finite or beyond the lattice's reach");
  }
}

template <class BaseOf>
BhmPrediction SparseBhm::kernelSum(const double* ex, std::int32_t i0, std::int32_t i1, const double* ey,
                                   std::int32_t j0, std::int32_t j1, BaseOf&& base_of) const {
  const double cut = config_.kernel_cutoff, prior_var = config_.prior_variance;
  const std::int32_t B = config_.block_size_hinges;
  double mu_a = config_.use_bias ? bias_mean_ : 0.0;
  double s2 = config_.use_bias ? bias_var_ : 0.0;
  double prior_s2 = config_.use_bias ? prior_var : 0.0;
  bool reached = false;
  for (std::int32_t j = j0; j <= j1; ++j) {
    if (ey[j - j0] < cut) continue;
    const std::int32_t bj = floorDiv(j, B);
    for (std::int32_t i = i0; i <= i1; ++i) {
      const double phi = ex[i - i0] * ey[j - j0];
      if (phi < cut) continue;
      const std::int32_t bi = floorDiv(i, B);
      const std::int64_t base = base_of(bi, bj);
      prior_s2 += phi * phi * prior_var;
      if (base < 0) {
        s2 += phi * phi * prior_var;
        continue;
      }
      const std::int64_t slot = base + (i - bi * B) + (j - bj * B) * B;
      const double v = vars_[slot];
      reached = reached || v < prior_var;
      mu_a += phi * means_[slot];
      s2 += phi * phi * v;
    }
  }
  if (!reached) return {0.5, prior_s2};
  return {sigmoid(mu_a / std::sqrt(1.0 + kPi * s2 / 8.0)), s2};
}

BhmPrediction SparseBhm::predict(double x, double y) const {
  requireInReach("predict", x, y);
  const double s = config_.hinge_spacing_m, g = config_.gamma;
  std::int32_t i0, i1, j0, j1;
  latticeRange(x, cutoff_radius_m_, s, &i0, &i1);
  latticeRange(y, cutoff_radius_m_, s, &j0, &j1);
  std::array<double, kMaxNeighbourhoodSide> ex{}, ey{};
  for (std::int32_t i = i0; i <= i1; ++i) ex[i - i0] = std::exp(-g * (x - i * s) * (x - i * s));
  for (std::int32_t j = j0; j <= j1; ++j) ey[j - j0] = std::exp(-g * (y - j * s) * (y - j * s));
  // Block lookups are cached across consecutive hinges; `cache_valid` (not a sentinel key: every
  // 64-bit value is some block's key) says whether the cache holds anything yet.
  bool cache_valid = false;
  std::uint64_t cached_key = 0;
  std::int64_t cached_base = -1;
  return kernelSum(ex.data(), i0, i1, ey.data(), j0, j1, [&](std::int32_t bi, std::int32_t bj) {
    const std::uint64_t key = BlockIndex::key(bi, bj);
    if (!cache_valid || key != cached_key) {
      cache_valid = true;
      cached_key = key;
      const std::int32_t b = blocks_.find(bi, bj);
      cached_base = b < 0 ? -1 : static_cast<std::int64_t>(b) * blocks_.blockArea();
    }
    return cached_base;
  });
}

void SparseBhm::predictRow(const GridGeometry& grid, int row, int col_begin, int col_end, BhmPrediction* out) const {
  if (col_end <= col_begin) return;
  requirePositive("GridGeometry::resolution_m", grid.resolution_m);
  const double y = grid.cellCentreY(row);
  const double x_first = grid.cellCentreX(col_begin), x_last = grid.cellCentreX(col_end - 1);
  requireInReach("predictRow", x_first, y);
  requireInReach("predictRow", x_last, y);
  const double s = config_.hinge_spacing_m, g = config_.gamma;
  const std::int32_t B = config_.block_size_hinges;
  // The row's hinge rows and their kernel factors, once for all cells.
  std::int32_t j0, j1, i_lo, i_unused, i_unused2, i_hi;
  latticeRange(y, cutoff_radius_m_, s, &j0, &j1);
  latticeRange(x_first, cutoff_radius_m_, s, &i_lo, &i_unused);
  latticeRange(x_last, cutoff_radius_m_, s, &i_unused2, &i_hi);
  std::array<double, kMaxNeighbourhoodSide> ex{}, ey{};
  for (std::int32_t j = j0; j <= j1; ++j) ey[j - j0] = std::exp(-g * (y - j * s) * (y - j * s));
  // Slot bases of every block the row's kernels can reach: a small table instead of hash lookups.
  const std::int32_t bi0 = floorDiv(i_lo, B), bi1 = floorDiv(i_hi, B);
  const std::int32_t bj0 = floorDiv(j0, B), bj1 = floorDiv(j1, B);
  const std::int32_t nbi = bi1 - bi0 + 1;
  std::vector<std::int64_t> bases(static_cast<std::size_t>(nbi) * static_cast<std::size_t>(bj1 - bj0 + 1));
  for (std::int32_t bj = bj0; bj <= bj1; ++bj) {
    for (std::int32_t bi = bi0; bi <= bi1; ++bi) {
      const std::int32_t b = blocks_.find(bi, bj);
      bases[static_cast<std::size_t>((bj - bj0) * nbi + (bi - bi0))] =
          b < 0 ? -1 : static_cast<std::int64_t>(b) * blocks_.blockArea();
    }
  }
  const auto base_of = [&](std::int32_t bi, std::int32_t bj) {
    return bases[static_cast<std::size_t>((bj - bj0) * nbi + (bi - bi0))];
  };
  for (int col = col_begin; col < col_end; ++col) {
    const double x = grid.cellCentreX(col);
    std::int32_t i0, i1;
    latticeRange(x, cutoff_radius_m_, s, &i0, &i1);
    for (std::int32_t i = i0; i <= i1; ++i) ex[i - i0] = std::exp(-g * (x - i * s) * (x - i * s));
    out[col - col_begin] = kernelSum(ex.data(), i0, i1, ey.data(), j0, j1, base_of);
  }
}

std::vector<BhmPrediction> SparseBhm::predict(const std::vector<Point2>& points) const {
  std::vector<BhmPrediction> out(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) out[k] = predict(points[k].x_m, points[k].y_m);
  return out;
}

GridPrediction SparseBhm::predictGrid(const GridGeometry& grid) const {
  requireField(grid.size_x >= 0 && grid.size_y >= 0, "GridGeometry::size_x/size_y", ">= 0", grid.size_x);
  requirePositive("GridGeometry::resolution_m", grid.resolution_m);
  GridPrediction out{cv::Mat(grid.size_y, grid.size_x, CV_32F), cv::Mat(grid.size_y, grid.size_x, CV_32F)};
  // Straight into the (continuous) matrices, row-major like predictBlock's outputs.
  if (grid.size_x > 0 && grid.size_y > 0) {
    predictBlock(grid, 0, 0, grid.size_x, grid.size_y, out.p_occupied.ptr<float>(0), out.variance.ptr<float>(0),
                 nullptr);
  }
  return out;
}

bool SparseBhm::hingePosterior(const HingeIndex& h, double* mean, double* variance) const {
  const std::int64_t slot = findSlot(h);
  if (slot < 0) return false;
  if (mean) *mean = means_[slot];
  if (variance) *variance = vars_[slot];
  return true;
}

void SparseBhm::forEachHinge(const std::function<void(const HingeIndex&, double, double)>& f) const {
  const std::int32_t B = config_.block_size_hinges;
  const std::size_t area = static_cast<std::size_t>(blocks_.blockArea());
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const auto [bi, bj] = blocks_.coord(b);
    for (std::int32_t lj = 0; lj < B; ++lj) {
      for (std::int32_t li = 0; li < B; ++li) {
        const std::size_t slot = b * area + static_cast<std::size_t>(li + lj * B);
        f(HingeIndex{bi * B + li, bj * B + lj}, means_[slot], vars_[slot]);
      }
    }
  }
}

std::size_t SparseBhm::numUpdatedHinges() const {
  return static_cast<std::size_t>(
      std::count_if(vars_.begin(), vars_.end(), [&](double v) { return v < config_.prior_variance; }));
}

std::size_t SparseBhm::memoryBytes() const {
  const std::size_t doubles = means_.capacity() + vars_.capacity() + m0_.capacity() + s0_.capacity() +
                              prec_.capacity() + rhs_.capacity() + s_post_.capacity() + s_new_.capacity() + mu_.capacity() + r_.capacity() +
                              z_.capacity() + p_.capacity() + ap_.capacity() + phi_p_.capacity() +
                              xi_lambda_.capacity() + val_.capacity() + offset_mean_.capacity() +
                              offset_var_.capacity() + labels_.capacity();
  const std::size_t ints = local_of_slot_.capacity() + row_ptr_.capacity() + col_.capacity() + col_ptr_.capacity() +
                           row_of_.capacity() + fill_.capacity() + 2 * val_t_.capacity() + 2 * row_t_.capacity() +
                           2 * updated_in_.capacity();  // 64-bit stamps
  return sizeof(*this) + doubles * sizeof(double) + ints * sizeof(std::int32_t) +
         (active_slots_.capacity() + rejected_slots_.capacity()) * sizeof(std::uint64_t) + blocks_.memoryBytes();
}

void SparseBhm::save(const std::string& path) const {
  Writer w;
  for (char c : kMagic) w.put(c);
  w.put(kFileVersion);
  w.put(config_.hinge_spacing_m);
  w.put(config_.gamma);
  w.put(config_.kernel_cutoff);
  w.put(config_.prior_variance);
  w.put(static_cast<std::uint8_t>(config_.use_bias));
  w.put(static_cast<std::int32_t>(config_.em_iterations));
  w.put(static_cast<std::int32_t>(config_.cg_max_iterations));
  w.put(config_.cg_relative_tolerance);
  w.put(static_cast<std::int32_t>(config_.block_size_hinges));
  w.put(bias_mean_);
  w.put(bias_var_);
  w.put(static_cast<std::uint64_t>(scans_));
  w.put(static_cast<std::uint64_t>(blocks_.size()));
  w.putArray(blocks_.keys());
  w.putArray(means_);
  w.putArray(vars_);
  const std::uint64_t sum = fnv1a(w.bytes().data(), w.bytes().size());
  w.put(sum);

  try {
    writeFileAtomic(path, std::string(w.bytes().begin(), w.bytes().end()));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("SparseBhm::save: ") + e.what());
  }
}

SparseBhm SparseBhm::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("SparseBhm::load: cannot open '" + path + "'");
  std::vector<char> buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (buf.size() < sizeof(kMagic) + sizeof(std::uint32_t) + sizeof(std::uint64_t) ||
      std::memcmp(buf.data(), kMagic, sizeof(kMagic)) != 0) {
    throw std::runtime_error("SparseBhm::load: '" + path + "' is not a hilbert_explorer map file");
  }
  std::uint32_t version;
  std::memcpy(&version, buf.data() + sizeof(kMagic), sizeof(version));
  if (version == 0) {
    throw std::runtime_error("SparseBhm::load: '" + path + "' has an invalid format version 0");
  }
  if (version > kFileVersion) {
    throw std::runtime_error("SparseBhm::load: '" + path + "' has format version " + std::to_string(version) +
                             ", newer than this library's " + std::to_string(kFileVersion));
  }
  const std::size_t body = buf.size() - sizeof(std::uint64_t);
  std::uint64_t stored_sum;
  std::memcpy(&stored_sum, buf.data() + body, sizeof(stored_sum));
  if (fnv1a(buf.data(), body) != stored_sum) {
    throw std::runtime_error("SparseBhm::load: '" + path + "' is corrupt or truncated (checksum mismatch)");
  }
  Reader r(buf, body, path);
  for (std::size_t k = 0; k < sizeof(kMagic); ++k) r.get<char>();
  r.get<std::uint32_t>();
  Config c;
  c.hinge_spacing_m = r.get<double>();
  c.gamma = r.get<double>();
  c.kernel_cutoff = r.get<double>();
  c.prior_variance = r.get<double>();
  c.use_bias = r.get<std::uint8_t>() != 0;
  c.em_iterations = r.get<std::int32_t>();
  c.cg_max_iterations = r.get<std::int32_t>();
  c.cg_relative_tolerance = r.get<double>();
  c.block_size_hinges = r.get<std::int32_t>();
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(std::string("holding an invalid config: ") + e.what());
  }
  SparseBhm map(c);
  map.bias_mean_ = r.get<double>();
  map.bias_var_ = r.get<double>();
  map.scans_ = static_cast<std::size_t>(r.get<std::uint64_t>());
  const auto blocks = r.get<std::uint64_t>();
  std::vector<std::uint64_t> keys;
  r.getArray(&keys, blocks);
  const std::size_t hinges = blocks * static_cast<std::size_t>(map.blocks_.blockArea());
  r.getArray(&map.means_, hinges);
  r.getArray(&map.vars_, hinges);
  if (r.pos() != body) r.fail("longer than its header says");
  // Blocks update() can allocate hold hinges within a kernel's reach of the lattice's bounds;
  // others would overflow the int32 hinge arithmetic.
  const std::int64_t B = c.block_size_hinges;
  const std::int64_t reach = (std::int64_t{1} << 29) + kMaxNeighbourhoodSide;
  for (const std::uint64_t key : keys) {
    const BlockIndex::BlockCoord b = BlockIndex::unpack(key);
    for (const std::int64_t first : {b.bi * B, b.bj * B}) {
      if (first + B - 1 < -reach || first > reach) {
        r.fail("corrupt (block (" + std::to_string(b.bi) + ", " + std::to_string(b.bj) + ") is beyond the lattice's reach)");
      }
    }
    if (!map.blocks_.add(key)) {
      r.fail("corrupt (duplicate block)");
    }
  }
  const auto checkWeight = [&](const std::string& what, double mean, double var) {
    if (!(std::abs(mean) <= kMaxAbsWeightMean) || !(var >= kMinWeightVariance && var <= kMaxWeightVariance)) {
      std::ostringstream os;
      os << "corrupt (" << what << " has mean " << mean << " and variance " << var
         << "; a map holds |mean| <= 1e100 and variances in [1e-100, 1e100])";
      r.fail(os.str());
    }
  };
  // A map without bias keeps its bias at (0, 0); with it, the bias is one more weight.
  if (c.use_bias) {
    checkWeight("the bias", map.bias_mean_, map.bias_var_);
  } else if (map.bias_mean_ != 0.0 || map.bias_var_ != 0.0) {
    r.fail("corrupt (a bias in a map without one)");
  }
  for (std::size_t k = 0; k < hinges; ++k) {
    if (!(std::abs(map.means_[k]) <= kMaxAbsWeightMean) ||
        !(map.vars_[k] >= kMinWeightVariance && map.vars_[k] <= kMaxWeightVariance)) {
      checkWeight("hinge slot " + std::to_string(k), map.means_[k], map.vars_[k]);
    }
  }
  map.local_of_slot_.assign(hinges, -1);
  map.updated_in_.assign(hinges, 0);  // no update of this process changed them
  return map;
}

}  // namespace hilbert_explorer
