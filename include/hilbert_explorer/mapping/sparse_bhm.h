#pragma once
/// \file sparse_bhm.h
/// Sparse, sequential, variational Bayesian Hilbert Map (Senanayake & Ramos, CoRL 2017) on an
/// unbounded hinge lattice.
///
/// ## Model
/// Features phi(x) = [k(x, h_1), ..., k(x, h_M)] (and a constant 1 first with `use_bias`) with
/// k(x, h) = exp(-gamma |x - h|^2) set to 0
/// below `kernel_cutoff`, so a point touches only the hinges within
/// r_c = sqrt(-ln(kernel_cutoff) / gamma) of it. p(occupied | x, w) = sigmoid(w^T phi(x)).
/// Hinges h_ij = (i, j) * hinge_spacing_m for all integers i, j: the lattice has no bounds; hinges are
/// stored in square blocks of `block_size_hinges`^2 that are allocated when a training point's kernel
/// first reaches them, so memory grows with the explored area, not with a bounding box.
///
/// ## Posterior and update (one scan)
/// A factorised Gaussian q(w) = prod_m N(mu_m, s_m) is kept per hinge (plus the bias, if used). It is
/// sequential: the posterior after a scan is the prior of the next. For one scan with points
/// (x_n, y_n) and the Jaakkola-Jordan bound lambda(xi) = (sigmoid(xi) - 1/2) / (2 xi):
///   - the prior (mu0, s0) is the posterior before the scan and is held FIXED during the scan's EM
///     iterations (public BHM codes feed each iterate back as the prior, counting the scan's data
///     once per iteration; we do not);
///   - xi starts from the current posterior: xi_n^2 = phi_n^T (S + mu mu^T) phi_n (not reset to 1);
///   - the precision is P = S0^-1 + 2 Phi^T Lambda Phi. The optimal factorised q has the exact mean
///     of the coupled system  P mu = S0^-1 mu0 + Phi^T (y - 1/2)  and variances s_m = 1 / P_mm.
///     We solve the coupled sparse system by Jacobi-preconditioned conjugate gradients over the
///     hinges the scan touches, warm-started at the prior mean. The per-hinge shortcut
///     mu_m = s_m (mu0_m / s0_m + sum_n phi_nm (y_n - 1/2)) used by public diagonal codes ignores
///     the coupling of overlapping kernels, double-counts evidence and is measurably worse (see
///     ../shared/notes/algorithms.md); it is not offered.
///   - then xi is re-estimated from the new posterior; `em_iterations` repeats (1 is enough in
///     practice because xi starts from the posterior).
/// Hinges the scan's kernels do not reach keep their posterior exactly (their rows of P are the
/// prior's), so the cost of an update is O(nnz(Phi) * cg_iterations), independent of the map size.
///
/// ## Prediction
/// mu_a = phi^T mu, s_a^2 = phi^T S phi (the latent predictive variance, reported as `variance`),
/// p(occupied) = sigmoid(mu_a / sqrt(1 + pi s_a^2 / 8)) (probit approximation). A point whose
/// kernel neighbourhood holds no hinge any data has reached returns the prior predictive exactly:
/// p = 0.5 and s_a^2 = prior_variance * (sum phi^2, + 1 with the bias), whatever the learnt bias.
/// Cost per point: O((2 r_c / hinge_spacing_m + 1)^2).
///
/// ## Unseen space reads unknown: no global bias by default
/// Without the bias (the default) mu_a is a sum of kernels of hinges with data, so it fades
/// continuously to 0 (p = 0.5, entropy ln 2) within r_c of the last hinge any data reached: space
/// behind a wall reads as unknown right up to the wall's blur, which reaches r_c (about one kernel
/// radius) beyond the hits. With `use_bias = true` the learnt bias (negative, because most training
/// points are free) is added wherever any hinge within r_c has
/// data: the space just behind a wall then reads p ~ 0.26 (free!) and jumps to 0.5 one kernel
/// radius further out. The held-out AUC is the same either way (docs/benchmarks.md).
///
/// Frames and units: the map frame, metres; gamma in 1/m^2.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "hilbert_explorer/geometry/block_index.h"
#include "hilbert_explorer/geometry/grid_geometry.h"
#include "hilbert_explorer/mapping/training_data.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

/// Integer lattice coordinates of a hinge: its position is (i, j) * hinge_spacing_m.
struct HingeIndex {
  std::int32_t i = 0;
  std::int32_t j = 0;
  friend bool operator==(const HingeIndex& a, const HingeIndex& b) { return a.i == b.i && a.j == b.j; }
};

/// Occupancy prediction at one point.
struct BhmPrediction {
  double p_occupied = 0.5;  ///< probit-approximated occupancy probability in [0, 1]
  double variance = 0.0;    ///< latent predictive variance s_a^2 = phi^T S phi (> 0)
};

/// Predictions on a GridGeometry: CV_32F matrices of size_y x size_x (Mat row iy = grid row iy).
struct GridPrediction {
  cv::Mat p_occupied;
  cv::Mat variance;
};

/// Binary entropy in nats, H(p) = -p ln p - (1-p) ln(1-p); 0 at p in {0, 1}, ln 2 at p = 0.5.
double binaryEntropy(double p);

/// A kernel of the map: hinge lattice spacing (m), RBF precision gamma (1/m^2) and cut-off.
struct BhmKernel {
  double hinge_spacing_m;
  double gamma;
  double kernel_cutoff;
};

/// The project's two kernels, in one place.
/// - kSharpKernel, the library's default (SparseBhm::Config, hilbert-map, the ROS mapping): chosen
///   on the Intel log's random-point protocol (docs/benchmarks.md, "Mapping"), where against the
///   smooth kernel it scores a higher held-out AUC on every split at less cost per scan (a point
///   reaches fewer hinges). A kernel cut off at c leaves p a step of about c |w| where it ends:
///   2 % keeps that small.
/// - kSmoothKernel, the explorer's (Explorer::Config): it smears out the dots that people and
///   clutter leave in free space, which the sharp kernel keeps and which cost the planners paths
///   round specks; every exploration figure in docs/benchmarks.md is measured with it.
inline constexpr BhmKernel kSharpKernel{0.2, 50.0, 0.02};
inline constexpr BhmKernel kSmoothKernel{0.25, 27.0, 1e-3};

class SparseBhm {
 public:
  struct Config {
    // The kernel: kSharpKernel (above), the library's default.
    double hinge_spacing_m = kSharpKernel.hinge_spacing_m;  ///< lattice spacing of the hinge points
    double gamma = kSharpKernel.gamma;  ///< RBF precision, 1/m^2 (length-scale 1/sqrt(2 gamma): 0.1 m by default)
    /// Kernel values below this are 0 (sparsity); in (0, 1). Kernel radius
    /// r_c = sqrt(-ln(kernel_cutoff) / gamma): 0.280 m by default.
    double kernel_cutoff = kSharpKernel.kernel_cutoff;
    double prior_variance = 10.0;     ///< initial variance of every weight (1e4 overfits, see notes),
                                      ///< in [kMinWeightVariance, kMaxWeightVariance]
    /// Add the constant feature 1 (its own weight). Off by default: see "Unseen space reads
    /// unknown" in the file comment.
    bool use_bias = false;
    int em_iterations = 1;            ///< variational EM iterations per scan (>= 1)
    int cg_max_iterations = 50;       ///< cap on conjugate-gradient iterations per EM iteration
    /// Stop CG when |r| <= tol * |b|. 1e-4: the held-out AUC of a tighter tolerance with fewer CG
    /// iterations per scan (docs/benchmarks.md, "Mapping").
    double cg_relative_tolerance = 1e-4;
    int block_size_hinges = 16;       ///< hinges per block side (memory granularity)
    /// Throws std::invalid_argument naming the bad field.
    void validate() const;
    /// Radius beyond which a kernel is truncated, sqrt(-ln(kernel_cutoff) / gamma), metres.
    double cutoffRadius() const;
    /// Sets hinge_spacing_m, gamma and kernel_cutoff.
    void setKernel(const BhmKernel& k) {
      hinge_spacing_m = k.hinge_spacing_m;
      gamma = k.gamma;
      kernel_cutoff = k.kernel_cutoff;
    }
  };

  /// What one update did.
  struct UpdateStats {
    std::size_t points = 0;         ///< training points used
    std::size_t active_hinges = 0;  ///< weights solved for (selected hinges the points reach, + bias)
    std::size_t feature_nnz = 0;    ///< non-zeros of Phi over the active hinges
    int cg_iterations = 0;          ///< summed over EM iterations
    /// EM iterations whose CG stopped at cg_max_iterations above its tolerance (then the mean is
    /// the last iterate, not the solution: reported so that it cannot pass silently).
    int cg_capped = 0;
    double cg_relative_residual = 0.0;  ///< at the end of the last solve
  };

  /// Bounds on every weight a map holds (variances, and |means|), far beyond any a map learns:
  /// they keep precisions 1 / variance and the kernel sums of predict() finite. The prior
  /// variance must lie within them and load() refuses a file whose weights do not.
  static constexpr double kMinWeightVariance = 1e-100;
  static constexpr double kMaxWeightVariance = 1e100;
  static constexpr double kMaxAbsWeightMean = 1e100;

  SparseBhm();  ///< default Config
  explicit SparseBhm(const Config& config);

  /// Integrates one scan's labelled points (sequential Bayesian update, see the file comment).
  /// Throws std::invalid_argument on a non-finite coordinate or one beyond maxAbsCoordinateM()
  /// (nothing is changed then).
  UpdateStats update(const std::vector<LabelledPoint>& points);

  /// As update(points), but only the hinges for which `is_selected(index)` holds are solved for;
  /// the kernels of the others still contribute to the points' logits with their current posterior
  /// as a fixed offset, and their posterior is left bit-identical. Used by the hinge selectors.
  /// If `is_selected` throws, the exception propagates and the posterior is unchanged (blocks
  /// allocated on the way stay, at the prior).
  UpdateStats update(const std::vector<LabelledPoint>& points,
                     const std::function<bool(const HingeIndex&)>& is_selected);

  /// As update(points), but every hinge of every allocated block is solved for, as a plain BHM
  /// over the whole map does (for comparison with the local update: the result is the same up to
  /// CG round-off, since hinges the points do not reach only carry their prior, but the cost
  /// grows with the map: O(numHinges() * cg_iterations)).
  UpdateStats updateAllHinges(const std::vector<LabelledPoint>& points);

  /// Prediction at one point. O((2 r_c / spacing + 1)^2). Throws std::invalid_argument for a
  /// non-finite point or one beyond maxAbsCoordinateM().
  BhmPrediction predict(double x_m, double y_m) const;
  /// The lattice covers |x|, |y| <= hinge_spacing_m * 2^29 (134,000 km at 0.25 m).
  double maxAbsCoordinateM() const;
  /// Predictions at many points (same order).
  std::vector<BhmPrediction> predict(const std::vector<Point2>& points) const;
  /// Predictions at the centres of cells [col_begin, col_end) of row `row` of `grid`, into
  /// out[0 .. col_end - col_begin). Bit-identical to predict() at grid.cellCentreX/Y, about twice
  /// as fast: the row's kernel factors and block lookups are shared by its cells. Like every const
  /// method, safe to call from several threads at once. Throws like predict() for a row out of reach.
  void predictRow(const GridGeometry& grid, int row, int col_begin, int col_end, BhmPrediction* out) const;
  /// Predictions at the centres of a rectangle of cells of `grid` (any indices: the grid's size is
  /// not used): columns [col_begin, col_begin + width) x rows [row_begin, row_begin + height), cell
  /// (c, r) at (grid.cellCentreX(c), grid.cellCentreY(r)). `spans` (optional, `height` entries)
  /// restricts row k to the absolute columns [spans[k].first, spans[k].second) inside the
  /// rectangle; other cells are not computed and their outputs are left alone. Outputs: row-major
  /// width x height arrays (cell (c, row_begin + k) at k * width + c - col_begin): probability,
  /// latent variance and, unless null, the entropy H(p) in nats.
  ///
  /// Equal to predict() at the same centres up to round-off: the same truncated kernel and the
  /// same cut-off decisions, only summed in another order (tested against predict to 1e-12 in p,
  /// entropy and relative variance). It is the fast path for windows (the fused map's refresh,
  /// predictGrid): the kernel is separable, exp(-g|x - h|^2) = exp(-g dx^2) exp(-g dy^2), and
  /// cells and hinges both lie on lattices, so per tile of cells (at most 64 x 64) it
  ///   1. evaluates exp(-g dx^2) once per (cell column, hinge column) and exp(-g dy^2) once per
  ///      (cell row, hinge row) instead of once per (cell, hinge);
  ///   2. gathers the tile's hinge means and variances into dense arrays (no block lookups per
  ///      hinge) and, per (hinge row, cell column), prefix sums over the column's hinges sorted by
  ///      their x factor;
  ///   3. per cell and hinge row adds the y factor times one prefix sum: the truncation keeps the
  ///      hinges whose factor product is >= kernel_cutoff, which in that order is a prefix whose
  ///      length is the same for the whole tile except at about one position per row, decided
  ///      per cell with the exact product test predict() uses;
  ///   4. turns the logits and variances into p and H with vectorised exp/log (one exp and one log
  ///      per cell: H = log(1 + t) + |a| t / (1 + t), t = exp(-|a|), a the probit-scaled logit).
  /// Cost per cell about (2 r_c / hinge_spacing_m + 1) multiply-adds per moment instead of its
  /// square, plus O(1) transcendental functions. Throws like predict() for cells out of reach.
  ///
  /// With `last_update_only` (width x height flags, indexed like the outputs) only the cells (of
  /// the spans) whose kernel neighbourhood (their lattice band in x and y, a superset of the hinges
  /// their prediction reads) holds a hinge the last update solved for are computed and flagged 1;
  /// the others are flagged 0 and their outputs left alone: the last update cannot have changed
  /// their prediction (exactly so without the global bias, which moves every informed cell).
  /// Tiles without such a hinge cost almost nothing.
  void predictBlock(const GridGeometry& grid, int col_begin, int row_begin, int width, int height, float* p,
                    float* variance, float* entropy, const std::pair<int, int>* spans = nullptr,
                    std::uint8_t* last_update_only = nullptr) const;
  /// Predictions at the centres of a grid's cells (tile by tile with predictBlock).
  GridPrediction predictGrid(const GridGeometry& grid) const;

  /// Posterior of one hinge (the prior for a hinge no data reached). Returns false and leaves the
  /// outputs alone if its block is not allocated.
  bool hingePosterior(const HingeIndex& h, double* mean, double* variance) const;
  /// Calls f(index, mean, variance) for every hinge in an allocated block.
  void forEachHinge(const std::function<void(const HingeIndex&, double, double)>& f) const;
  /// Lattice index of the hinge nearest to a point (throws like predict() beyond the lattice).
  HingeIndex nearestHinge(double x_m, double y_m) const;
  /// Position of a hinge in metres.
  Point2 hingePosition(const HingeIndex& h) const;

  double biasMean() const { return bias_mean_; }
  double biasVariance() const { return bias_var_; }
  std::size_t numBlocks() const { return blocks_.size(); }
  /// Hinges in allocated blocks (numBlocks() * block_size_hinges^2).
  std::size_t numHinges() const { return means_.size(); }
  /// Hinges whose posterior differs from the prior (some data reached them).
  std::size_t numUpdatedHinges() const;
  std::size_t scansIntegrated() const { return scans_; }
  /// Bytes held by the posterior (and the update stamps), the block index and scratch space.
  std::size_t memoryBytes() const;
  const Config& config() const { return config_; }

  /// Writes the map (config, hinge lattice, posterior) to a versioned binary file, atomically
  /// (a temporary file renamed into place). Throws std::runtime_error on I/O failure.
  void save(const std::string& path) const;
  /// Reads a file written by save(). A missing, corrupt (checksum), truncated, foreign or
  /// newer-version file throws std::runtime_error saying which, and so does one holding what no
  /// map holds: an invalid config, a duplicate block, a block beyond the lattice's reach (see
  /// maxAbsCoordinateM()), a weight outside the bounds above. Predictions after load are
  /// bit-identical to those of the saved map. O(file size).
  static SparseBhm load(const std::string& path);
  /// Version written by save(); load() refuses anything newer.
  static constexpr std::uint32_t kFileVersion = 1;

 private:
  struct PointFeatures;
  /// Slot of a hinge in means_/vars_, allocating its block if `allocate`; -1 if absent.
  std::int64_t slotOf(const HingeIndex& h, bool allocate);
  std::int64_t findSlot(const HingeIndex& h) const;
  void requireInReach(const char* who, double x_m, double y_m) const;
  void predictTile(const GridGeometry& grid, int col_begin, int row_begin, int width, int height, int stride,
                   float* p, float* variance, float* entropy, const std::pair<int, int>* spans,
                   std::uint8_t* changed) const;
  // The steps of predictTile, on one TileFrame (sparse_bhm_block.cpp says what each computes).
  struct TileFrame;
  bool tileRows(TileFrame& f, const std::pair<int, int>* spans) const;
  void tileBands(TileFrame& f, const GridGeometry& grid) const;
  bool tileChangedCells(TileFrame& f, const GridGeometry& grid, std::uint8_t* changed) const;
  void tileColumnFactors(TileFrame& f, const GridGeometry& grid) const;
  void tileRowFactors(const TileFrame& f, const GridGeometry& grid) const;
  void tileHingeWindow(TileFrame& f) const;
  void tilePrefixSums(TileFrame& f) const;
  void tileCells(const TileFrame& f, float* p_out, float* var_out, float* ent_out) const;
  template <class BaseOf>
  BhmPrediction kernelSum(const double* ex, std::int32_t i0, std::int32_t i1, const double* ey, std::int32_t j0,
                          std::int32_t j1, BaseOf&& base_of) const;
  UpdateStats updateImpl(const std::vector<LabelledPoint>& points,
                         const std::function<bool(const HingeIndex&)>* is_selected, bool all_hinges);
  // The steps of updateImpl, on the scratch below (sparse_bhm.cpp says what each computes).
  void buildFeatureRows(const std::vector<LabelledPoint>& points, const std::function<bool(const HingeIndex&)>* is_selected,
                        bool all_hinges);
  void transposeFeatureRows();
  void emIteration(UpdateStats& stats);
  void solveCg(UpdateStats& stats);
  void phiTransposeTimes(const std::vector<double>& t, std::vector<double>& out) const;
  void phiTimes(const std::vector<double>& v, std::vector<double>& out) const;
  void applyPrecision(const std::vector<double>& v, std::vector<double>& out, bool phi_v_known);

  Config config_;
  double cutoff_radius_m_ = 0.0;
  BlockIndex blocks_;            ///< the hinge blocks (block_size_hinges^2 hinges each)
  std::vector<double> means_;   ///< per hinge slot (BlockIndex::slot)
  std::vector<double> vars_;
  std::vector<std::uint64_t> updated_in_;  ///< per slot: number of the last update that solved for it (0: none)
  double bias_mean_ = 0.0;
  double bias_var_ = 0.0;
  std::size_t scans_ = 0;

  // Scratch reused across updates (no allocation per scan once warm).
  std::vector<std::int32_t> local_of_slot_;  ///< -1, the active index of a slot in this update, or -2 (refused)
  std::vector<std::int64_t> active_slots_;
  std::vector<std::int64_t> rejected_slots_;  ///< slots the selection refused in this update
  std::vector<std::int32_t> row_ptr_, col_;           ///< Phi over the active hinges, CSR
  std::vector<std::int32_t> col_ptr_, row_of_, fill_;  ///< its transpose, CSC
  std::vector<double> val_t_, row_t_;
  std::vector<double> val_, offset_mean_, offset_var_, labels_;
  std::vector<double> m0_, s0_, s_post_, s_new_, prec_, rhs_, mu_, r_, z_, p_, ap_, phi_p_, xi_lambda_;
};

}  // namespace hilbert_explorer
