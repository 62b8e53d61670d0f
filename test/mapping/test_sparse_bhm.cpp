// SparseBhm against a brute-force dense oracle of the same update, property tests, bad input,
// save / load.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <random>

#include "hilbert_explorer/mapping/sparse_bhm.h"

namespace he = hilbert_explorer;

namespace {

constexpr double kOracleTol = 1e-8;     // sparse vs dense posterior (CG run to 1e-13)
constexpr double kOrderTol = 1e-10;     // reordering points changes only round-off
constexpr double kBitIdentical = 0.0;
// predictBlock vs predict: sums in another order (round-off ~1e-15), then sigmoid and entropy
// in float, as the map products are stored: a few float ulps.
constexpr double kBlockTol = 1e-6;
constexpr double kFloatTol = 1e-7;      // a double stored as float: half an ulp of values up to 1, relative

he::SparseBhm::Config tightConfig() {
  he::SparseBhm::Config c;
  c.hinge_spacing_m = 0.5;
  c.gamma = 6.0;
  c.cg_relative_tolerance = 1e-13;
  c.cg_max_iterations = 2000;
  c.block_size_hinges = 4;  // several blocks even on a small problem
  return c;
}

std::vector<he::LabelledPoint> randomScan(std::mt19937& rng, int n, double x0, double x1, double y0, double y1) {
  std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1);
  std::vector<he::LabelledPoint> pts;
  for (int k = 0; k < n; ++k) {
    const double x = ux(rng), y = uy(rng);
    pts.push_back({x, y, (x + 0.5 * y) > 0.6 * (x1 + 0.5 * y1)});  // a straight "wall" boundary
  }
  return pts;
}

// Dense reference of the documented update, over every hinge of a fixed lattice window.
class DenseOracle {
 public:
  DenseOracle(const he::SparseBhm::Config& c, int i0, int i1, int j0, int j1) : c_(c) {
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) hinges_.push_back({i, j});
    const int M = static_cast<int>(hinges_.size()) + (c.use_bias ? 1 : 0);  // + bias (last)
    mu_ = Eigen::VectorXd::Zero(M);
    s_ = Eigen::VectorXd::Constant(M, c.prior_variance);
  }
  Eigen::RowVectorXd features(double x, double y) const {
    Eigen::RowVectorXd phi(hinges_.size() + (c_.use_bias ? 1 : 0));
    for (std::size_t m = 0; m < hinges_.size(); ++m) {
      const double dx = x - hinges_[m].i * c_.hinge_spacing_m, dy = y - hinges_[m].j * c_.hinge_spacing_m;
      const double k = std::exp(-c_.gamma * (dx * dx + dy * dy));
      phi[static_cast<Eigen::Index>(m)] = k < c_.kernel_cutoff ? 0.0 : k;
    }
    if (c_.use_bias) phi[static_cast<Eigen::Index>(hinges_.size())] = 1.0;
    return phi;
  }
  void update(const std::vector<he::LabelledPoint>& pts) {
    const Eigen::Index N = static_cast<Eigen::Index>(pts.size()), M = mu_.size();
    Eigen::MatrixXd Phi(N, M);
    Eigen::VectorXd y(N);
    for (Eigen::Index n = 0; n < N; ++n) {
      Phi.row(n) = features(pts[n].x_m, pts[n].y_m);
      y[n] = pts[n].occupied ? 1.0 : 0.0;
    }
    const Eigen::VectorXd mu0 = mu_, s0 = s_;
    for (int em = 0; em < c_.em_iterations; ++em) {
      Eigen::VectorXd lam(N);
      for (Eigen::Index n = 0; n < N; ++n) {
        const double a = Phi.row(n).dot(mu_);
        const double v = Phi.row(n).cwiseAbs2().dot(s_);
        const double xi = std::sqrt(v + a * a);
        lam[n] = (1.0 / (1.0 + std::exp(-xi)) - 0.5) / (2.0 * xi);
      }
      Eigen::MatrixXd P = Eigen::MatrixXd(s0.cwiseInverse().asDiagonal()) + 2.0 * Phi.transpose() * lam.asDiagonal() * Phi;
      const Eigen::VectorXd rhs = s0.cwiseInverse().cwiseProduct(mu0) + Phi.transpose() * (y.array() - 0.5).matrix();
      mu_ = P.ldlt().solve(rhs);
      s_ = P.diagonal().cwiseInverse();
    }
  }
  const std::vector<he::HingeIndex>& hinges() const { return hinges_; }
  const Eigen::VectorXd& mu() const { return mu_; }
  const Eigen::VectorXd& s() const { return s_; }

 private:
  he::SparseBhm::Config c_;
  std::vector<he::HingeIndex> hinges_;
  Eigen::VectorXd mu_, s_;
};

void expectMatchesOracle(const he::SparseBhm& map, const DenseOracle& oracle) {
  for (std::size_t m = 0; m < oracle.hinges().size(); ++m) {
    double mean = 0.0, var = map.config().prior_variance;
    map.hingePosterior(oracle.hinges()[m], &mean, &var);
    EXPECT_NEAR(mean, oracle.mu()[static_cast<Eigen::Index>(m)], kOracleTol) << "hinge " << m;
    EXPECT_NEAR(var, oracle.s()[static_cast<Eigen::Index>(m)], kOracleTol) << "hinge " << m;
  }
  if (!map.config().use_bias) {
    EXPECT_EQ(map.biasMean(), 0.0);
    EXPECT_EQ(map.biasVariance(), 0.0);
    return;
  }
  EXPECT_NEAR(map.biasMean(), oracle.mu()[oracle.mu().size() - 1], kOracleTol);
  EXPECT_NEAR(map.biasVariance(), oracle.s()[oracle.s().size() - 1], kOracleTol);
}

}  // namespace

TEST(SparseBhmOracle, CoupledMeanMatchesDenseSolveOverSequentialScans) {
  for (int em : {1, 3}) {
   for (bool bias : {false, true}) {
    he::SparseBhm::Config c = tightConfig();
    c.em_iterations = em;
    c.use_bias = bias;
    he::SparseBhm map(c);
    // The window covers every hinge the points' kernels reach (radius < 1.1 m).
    DenseOracle oracle(c, -4, 10, -4, 8);
    std::mt19937 rng(42);
    for (int scan = 0; scan < 4; ++scan) {
      const auto pts = randomScan(rng, 40, 0.0, 3.0, 0.0, 2.0);
      const auto st = map.update(pts);
      oracle.update(pts);
      EXPECT_LE(st.cg_relative_residual, 1e-12);
      expectMatchesOracle(map, oracle);
    }
   }
  }
}

TEST(SparseBhmOracle, SparseFeaturesMatchTruncatedKernel) {
  const he::SparseBhm::Config c = tightConfig();
  he::SparseBhm map(c);
  DenseOracle oracle(c, -4, 10, -4, 8);
  std::mt19937 rng(7);
  const auto pts = randomScan(rng, 30, 0.0, 3.0, 0.0, 2.0);
  map.update(pts);
  oracle.update(pts);
  // Prediction from the dense posterior, with the same formula.
  for (double x = -0.5; x < 3.5; x += 0.37) {
    for (double y = -0.5; y < 2.5; y += 0.41) {
      const Eigen::RowVectorXd phi = oracle.features(x, y);
      const double mu_a = phi.dot(oracle.mu()), s2 = phi.cwiseAbs2().dot(oracle.s());
      const double p = 1.0 / (1.0 + std::exp(-mu_a / std::sqrt(1.0 + M_PI * s2 / 8.0)));
      const auto pr = map.predict(x, y);
      EXPECT_NEAR(pr.p_occupied, p, kOracleTol) << x << "," << y;
      EXPECT_NEAR(pr.variance, s2, kOracleTol) << x << "," << y;
    }
  }
}

TEST(SparseBhmProperties, ProbabilitiesInUnitIntervalAndVariancePositive) {
  he::SparseBhm map;
  std::mt19937 rng(3);
  for (int s = 0; s < 5; ++s) map.update(randomScan(rng, 200, -3.0, 3.0, -3.0, 3.0));
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  for (int k = 0; k < 2000; ++k) {
    const auto pr = map.predict(u(rng), u(rng));
    EXPECT_GE(pr.p_occupied, 0.0);
    EXPECT_LE(pr.p_occupied, 1.0);
    EXPECT_GT(pr.variance, 0.0);
  }
}

TEST(SparseBhmProperties, VarianceShrinksWhereDataArrives) {
  he::SparseBhm map;
  std::mt19937 rng(5);
  const auto pts = randomScan(rng, 100, 0.0, 2.0, 0.0, 2.0);
  std::vector<double> before;
  for (const auto& p : pts) before.push_back(map.predict(p.x_m, p.y_m).variance);
  map.update(pts);
  for (std::size_t k = 0; k < pts.size(); ++k) EXPECT_LT(map.predict(pts[k].x_m, pts[k].y_m).variance, before[k]);
  // And again with a second pass over the same place.
  std::vector<double> mid;
  for (const auto& p : pts) mid.push_back(map.predict(p.x_m, p.y_m).variance);
  map.update(pts);
  for (std::size_t k = 0; k < pts.size(); ++k) EXPECT_LT(map.predict(pts[k].x_m, pts[k].y_m).variance, mid[k]);
}

TEST(SparseBhmProperties, PriorWhereNoDataArrived) {
  he::SparseBhm::Config c;
  c.use_bias = true;  // with the bias on, its learnt value must not leak into unexplored space
  he::SparseBhm map(c);
  const double r = map.config().cutoffRadius();
  const auto far_before = map.predict(50.0, -20.0);
  EXPECT_EQ(far_before.p_occupied, 0.5);
  std::mt19937 rng(9);
  map.update(randomScan(rng, 100, 0.0, 2.0, 0.0, 2.0));
  ASSERT_NE(map.biasMean(), 0.0);  // the learnt bias must not leak into unexplored space
  for (const auto& q : {he::Point2{50.0, -20.0}, he::Point2{2.0 + 2.0 * r + 0.01, 1.0}, he::Point2{-1e4, 1e4}}) {
    const auto pr = map.predict(q.x_m, q.y_m);
    EXPECT_EQ(pr.p_occupied, 0.5) << q.x_m << "," << q.y_m;
    EXPECT_GE(pr.variance, map.config().prior_variance);
  }
  EXPECT_EQ(map.predict(50.0, -20.0).variance, far_before.variance);
}

TEST(SparseBhmProperties, IndependentOfPointOrderWithinAScan) {
  std::mt19937 rng(11);
  const auto first = randomScan(rng, 150, 0.0, 4.0, 0.0, 3.0);
  const auto second = randomScan(rng, 150, 1.0, 5.0, 0.5, 3.5);
  he::SparseBhm a, b;
  a.update(first);
  a.update(second);
  auto shuffled1 = first, shuffled2 = second;
  std::shuffle(shuffled1.begin(), shuffled1.end(), rng);
  std::reverse(shuffled2.begin(), shuffled2.end());
  b.update(shuffled1);
  b.update(shuffled2);
  for (double x = -0.5; x < 5.5; x += 0.23) {
    for (double y = -0.5; y < 4.0; y += 0.29) {
      EXPECT_NEAR(a.predict(x, y).p_occupied, b.predict(x, y).p_occupied, kOrderTol);
      EXPECT_NEAR(a.predict(x, y).variance, b.predict(x, y).variance, kOrderTol);
    }
  }
}

TEST(SparseBhmProperties, SelectionLeavesUnselectedHingesBitIdentical) {
  he::SparseBhm map;
  std::mt19937 rng(13);
  map.update(randomScan(rng, 150, 0.0, 4.0, 0.0, 4.0));
  std::map<std::pair<int, int>, std::pair<double, double>> before;
  map.forEachHinge([&](const he::HingeIndex& h, double m, double v) { before[{h.i, h.j}] = {m, v}; });
  const auto sel = [](const he::HingeIndex& h) { return h.i < 8; };  // x < 2 m
  map.update(randomScan(rng, 150, 0.0, 4.0, 0.0, 4.0), sel);
  std::size_t changed = 0;
  map.forEachHinge([&](const he::HingeIndex& h, double m, double v) {
    const auto it = before.find({h.i, h.j});
    if (!sel(h) && it == before.end()) {  // in a block a selected hinge allocated: the prior
      EXPECT_EQ(m, 0.0);
      EXPECT_EQ(v, map.config().prior_variance);
    } else if (!sel(h)) {
      EXPECT_EQ(m - it->second.first, kBitIdentical);
      EXPECT_EQ(v - it->second.second, kBitIdentical);
    } else if (it != before.end() && it->second.second != v) {
      ++changed;
    }
  });
  EXPECT_GT(changed, 0u);
}

TEST(SparseBhmProperties, AllHingesUpdateEqualsLocalUpdate) {
  he::SparseBhm::Config c = tightConfig();
  he::SparseBhm local(c), all(c);
  std::mt19937 rng(17);
  for (int s = 0; s < 3; ++s) {
    const auto pts = randomScan(rng, 60, 2.0 * s, 2.0 * s + 3.0, 0.0, 2.0);
    local.update(pts);
    all.updateAllHinges(pts);
  }
  for (double x = -1.0; x < 8.0; x += 0.3) {
    EXPECT_NEAR(local.predict(x, 1.0).p_occupied, all.predict(x, 1.0).p_occupied, kOracleTol);
  }
}

TEST(SparseBhmConfig, EachInvalidFieldIsNamed) {
  struct Case {
    const char* field;
    void (*mutate)(he::SparseBhm::Config&);
  };
  const Case cases[] = {
      {"hinge_spacing_m", [](he::SparseBhm::Config& c) { c.hinge_spacing_m = 0.0; }},
      {"hinge_spacing_m", [](he::SparseBhm::Config& c) { c.hinge_spacing_m = std::nan(""); }},
      {"gamma", [](he::SparseBhm::Config& c) { c.gamma = -1.0; }},
      {"gamma", [](he::SparseBhm::Config& c) { c.gamma = 0.001; }},  // kernel spans too many hinges
      {"kernel_cutoff", [](he::SparseBhm::Config& c) { c.kernel_cutoff = 1.0; }},
      {"kernel_cutoff", [](he::SparseBhm::Config& c) { c.kernel_cutoff = 0.9; }},  // misses points
      {"prior_variance", [](he::SparseBhm::Config& c) { c.prior_variance = 0.0; }},
      {"em_iterations", [](he::SparseBhm::Config& c) { c.em_iterations = 0; }},
      {"cg_max_iterations", [](he::SparseBhm::Config& c) { c.cg_max_iterations = 0; }},
      {"cg_relative_tolerance", [](he::SparseBhm::Config& c) { c.cg_relative_tolerance = 0.0; }},
      {"block_size_hinges", [](he::SparseBhm::Config& c) { c.block_size_hinges = 0; }},
  };
  for (const Case& k : cases) {
    he::SparseBhm::Config c;
    k.mutate(c);
    try {
      he::SparseBhm map(c);
      ADD_FAILURE() << "accepted a bad " << k.field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(k.field), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(he::SparseBhm::Config().validate());
}

TEST(SparseBhmInput, NonFiniteTrainingPointIsRefusedAndChangesNothing) {
  he::SparseBhm map;
  std::vector<he::LabelledPoint> pts = {{1.0, 1.0, true}, {std::nan(""), 0.0, false}};
  EXPECT_THROW(map.update(pts), std::invalid_argument);
  pts[1] = {1e300, 0.0, false};  // would overflow the lattice index
  EXPECT_THROW(map.update(pts), std::invalid_argument);
  EXPECT_EQ(map.numHinges(), 0u);
  EXPECT_EQ(map.predict(1.0, 1.0).p_occupied, 0.5);
  EXPECT_THROW(map.predict(std::nan(""), 0.0), std::invalid_argument);
  EXPECT_THROW(map.predict(0.0, -1e300), std::invalid_argument);
  EXPECT_NO_THROW(map.predict(1e7, -1e7));
}

class SparseBhmFile : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = ::testing::TempDir() + "he_bhm_" + std::to_string(::getpid()) + ".bhm";
    std::mt19937 rng(21);
    for (int s = 0; s < 3; ++s) map_.update(randomScan(rng, 200, -2.0, 3.0, -1.0, 2.0));
    map_.save(path_);
  }
  void TearDown() override { std::remove(path_.c_str()); }
  std::vector<char> bytes() const {
    std::ifstream in(path_, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  void writeBytes(const std::vector<char>& b) const {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(b.data(), static_cast<std::streamsize>(b.size()));
  }
  void expectLoadFails(const std::string& needle) const {
    try {
      he::SparseBhm::load(path_);
      ADD_FAILURE() << "load accepted a bad file";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
  std::string path_;
  he::SparseBhm map_;
};

TEST_F(SparseBhmFile, LoadThenPredictIsBitIdentical) {
  const he::SparseBhm loaded = he::SparseBhm::load(path_);
  EXPECT_EQ(loaded.numHinges(), map_.numHinges());
  EXPECT_EQ(loaded.scansIntegrated(), map_.scansIntegrated());
  for (double x = -3.0; x < 4.0; x += 0.17) {
    for (double y = -2.0; y < 3.0; y += 0.19) {
      const auto a = map_.predict(x, y), b = loaded.predict(x, y);
      EXPECT_EQ(a.p_occupied, b.p_occupied);
      EXPECT_EQ(a.variance, b.variance);
    }
  }
  // And it keeps mapping identically.
  he::SparseBhm cont = he::SparseBhm::load(path_);
  std::mt19937 rng(99);
  const auto pts = randomScan(rng, 100, 0.0, 2.0, 0.0, 2.0);
  map_.update(pts);
  cont.update(pts);
  EXPECT_EQ(map_.predict(1.0, 1.0).p_occupied, cont.predict(1.0, 1.0).p_occupied);
}

TEST_F(SparseBhmFile, TruncatedFileIsRefused) {
  auto b = bytes();
  b.resize(b.size() / 2);
  writeBytes(b);
  expectLoadFails("corrupt or truncated");
}

TEST_F(SparseBhmFile, CorruptFileIsRefused) {
  auto b = bytes();
  b[b.size() / 2] ^= 0x5a;
  writeBytes(b);
  expectLoadFails("corrupt");
}

TEST_F(SparseBhmFile, NewerVersionIsRefused) {
  auto b = bytes();
  const std::uint32_t newer = he::SparseBhm::kFileVersion + 1;
  std::memcpy(b.data() + 8, &newer, sizeof(newer));
  writeBytes(b);
  expectLoadFails("newer");
}

namespace {

// The file layout (docs/mapping.md), for the tests that edit fields behind the checksum.
constexpr std::size_t kPriorVarianceOffset = 36, kBiasMeanOffset = 65, kKeysOffset = 97;

// Rewrites the trailing FNV-1a checksum so that a file edited on purpose reaches the parser.
void fixChecksum(std::vector<char>* b) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t k = 0; k + 8 < b->size(); ++k) {
    h ^= static_cast<unsigned char>((*b)[k]);
    h *= 1099511628211ull;
  }
  std::memcpy(b->data() + b->size() - 8, &h, 8);
}

}  // namespace

// Fuzzing finding: a file whose checksum is right but whose weights no map holds (a variance of
// -1.7e308) loaded, and predicted NaN. Each weight is now checked.
TEST_F(SparseBhmFile, ImpossibleWeightsAreRefused) {
  const std::vector<char> good = bytes();
  const std::size_t keys = map_.numBlocks() * sizeof(std::uint64_t);
  const std::size_t means = kKeysOffset + keys, vars = means + map_.numHinges() * sizeof(double);
  struct Case {
    std::size_t offset;
    double value;
  };
  for (const Case& c : {Case{vars + 8, -1.7e308}, Case{vars, 0.0}, Case{vars + 16, 1e-320}, Case{vars, 1e101},
                        Case{means + 24, std::nan("")}, Case{means, -1e101}, Case{kBiasMeanOffset + 8, 1.0} /* a bias variance in a map without a bias */,
                        Case{kBiasMeanOffset, std::numeric_limits<double>::infinity()}}) {
    std::vector<char> b = good;
    std::memcpy(b.data() + c.offset, &c.value, sizeof(double));
    fixChecksum(&b);
    writeBytes(b);
    expectLoadFails("corrupt (");
  }
  writeBytes(good);
  EXPECT_NO_THROW(he::SparseBhm::load(path_));
}

TEST_F(SparseBhmFile, ImpossibleConfigIsRefused) {
  std::vector<char> b = bytes();
  const double huge = 1e300;
  std::memcpy(b.data() + kPriorVarianceOffset, &huge, sizeof(double));
  fixChecksum(&b);
  writeBytes(b);
  expectLoadFails("holding an invalid config: SparseBhm::Config::prior_variance must be in [1e-100, 1e100]");
}

// A block no update can allocate (its hinges beyond the lattice's reach) would overflow the int32
// hinge arithmetic of forEachHinge and predict.
TEST_F(SparseBhmFile, BlockBeyondTheLatticeIsRefused) {
  std::vector<char> b = bytes();
  for (const std::uint64_t key : {he::BlockIndex::key(std::numeric_limits<std::int32_t>::max(), 0),
                                  he::BlockIndex::key(0, std::numeric_limits<std::int32_t>::min())}) {
    std::vector<char> e = b;
    std::memcpy(e.data() + kKeysOffset, &key, sizeof(key));
    fixChecksum(&e);
    writeBytes(e);
    expectLoadFails("beyond the lattice's reach");
  }
  // The farthest blocks an update can reach still load.
  he::SparseBhm far(map_.config());
  const double edge = far.maxAbsCoordinateM();
  far.update({{edge, -edge, true}, {-edge, edge, false}});
  far.save(path_);
  const he::SparseBhm back = he::SparseBhm::load(path_);
  EXPECT_EQ(back.predict(edge, -edge).p_occupied, far.predict(edge, -edge).p_occupied);
}

TEST_F(SparseBhmFile, BiasInAMapWithoutOneIsRefused) {
  he::SparseBhm::Config c;
  c.use_bias = false;
  he::SparseBhm nobias(c);
  nobias.save(path_);
  std::vector<char> b = bytes();
  const double one = 1.0;
  std::memcpy(b.data() + kBiasMeanOffset, &one, sizeof(double));
  fixChecksum(&b);
  writeBytes(b);
  expectLoadFails("a bias in a map without one");
}

// Fuzzing finding (UBSan): loading a map with no blocks passed a null pointer to memcpy.
TEST_F(SparseBhmFile, AnEmptyMapRoundTrips) {
  he::SparseBhm empty;
  empty.save(path_);
  ASSERT_EQ(bytes().size(), kKeysOffset + 8);  // header, no blocks, checksum
  const he::SparseBhm back = he::SparseBhm::load(path_);
  EXPECT_EQ(back.numBlocks(), 0u);
  EXPECT_EQ(back.predict(0.3, 0.4).variance, empty.predict(0.3, 0.4).variance);
}

TEST(SparseBhmConfig, PriorVarianceIsBounded) {
  he::SparseBhm::Config c;
  for (const double v : {1e-101, 1e101, 0.0, -1.0}) {
    c.prior_variance = v;
    EXPECT_THROW(c.validate(), std::invalid_argument) << v;
  }
  c.prior_variance = he::SparseBhm::kMaxWeightVariance;
  EXPECT_NO_THROW(c.validate());
}

TEST_F(SparseBhmFile, ForeignAndMissingFilesAreRefused) {
  writeBytes({'P', '5', '\n', '1', ' ', '1', '\n', '2', '5', '5', '\n', 'x', 'y', 'z'});
  expectLoadFails("not a hilbert_explorer map");
  std::remove(path_.c_str());
  expectLoadFails("cannot open");
}

// Regression: the block cache in predict() once used ~0 as "empty", which is the key of block
// (-1, -1), so the block just below and left of the origin was never read. Predictions must match
// a brute-force sum over hingePosterior() everywhere, on both sides of the origin.
TEST(SparseBhmOracle, PredictMatchesBruteForceSumInEveryQuadrant) {
  he::SparseBhm::Config c;
  c.block_size_hinges = 4;  // 1 m blocks: many block boundaries around the origin
  he::SparseBhm map(c);
  std::mt19937 rng(31);
  for (int s = 0; s < 3; ++s) map.update(randomScan(rng, 300, -3.0, 3.0, -3.0, 3.0));
  const double r2 = c.cutoffRadius() * c.cutoffRadius();
  std::uniform_real_distribution<double> u(-3.5, 3.5);
  int reached_points = 0;
  for (int k = 0; k < 500; ++k) {
    const double x = u(rng), y = u(rng);
    double mu = map.biasMean(), s2 = map.biasVariance();
    bool reached = false;
    for (int j = -20; j <= 20; ++j) {
      for (int i = -20; i <= 20; ++i) {
        const he::Point2 h = map.hingePosition({i, j});
        const double d2 = (x - h.x_m) * (x - h.x_m) + (y - h.y_m) * (y - h.y_m);
        const double phi = std::exp(-c.gamma * d2);
        if (d2 > r2 || phi < c.kernel_cutoff) continue;
        double m = 0.0, v = c.prior_variance;
        map.hingePosterior({i, j}, &m, &v);
        reached = reached || v < c.prior_variance;
        mu += phi * m;
        s2 += phi * phi * v;
      }
    }
    reached_points += reached ? 1 : 0;
    const double p = 1.0 / (1.0 + std::exp(-mu / std::sqrt(1.0 + M_PI * s2 / 8.0)));
    EXPECT_NEAR(map.predict(x, y).p_occupied, p, kOracleTol) << x << "," << y;
  }
  // Most query points lie where data reached (the oracle then sums learnt weights, not priors).
  EXPECT_GT(reached_points, 400);
}

TEST(SparseBhmOracle, PredictRowIsBitIdenticalAndPredictGridEqualToPointPredictions) {
  he::SparseBhm::Config cfg;
  cfg.block_size_hinges = 4;
  he::SparseBhm map(cfg);
  std::mt19937 rng(41);
  for (int s = 0; s < 3; ++s) map.update(randomScan(rng, 300, -3.0, 3.0, -3.0, 3.0));
  he::GridGeometry grid{-4.03, -3.97, 0.07, 117, 113};
  const he::GridPrediction g = map.predictGrid(grid);
  std::vector<he::BhmPrediction> row(40);
  for (int r = 0; r < grid.size_y; ++r) {
    for (int c = 0; c < grid.size_x; ++c) {
      // predictGrid goes through predictBlock: equal up to round-off, then stored as float.
      const auto p = map.predict(grid.cellCentreX(c), grid.cellCentreY(r));
      ASSERT_NEAR(g.p_occupied.at<float>(r, c), p.p_occupied, kFloatTol);
      ASSERT_NEAR(g.variance.at<float>(r, c), p.variance, kFloatTol * p.variance);
    }
    map.predictRow(grid, r, 30, 70, row.data());  // a segment, as the fused map asks for
    for (int c = 30; c < 70; ++c) {
      const auto p = map.predict(grid.cellCentreX(c), grid.cellCentreY(r));
      ASSERT_EQ(row[static_cast<std::size_t>(c - 30)].p_occupied, p.p_occupied);
      ASSERT_EQ(row[static_cast<std::size_t>(c - 30)].variance, p.variance);
    }
  }
  EXPECT_THROW(map.predictRow({0.0, 1e300, 0.1, 10, 10}, 0, 0, 10, row.data()), std::invalid_argument);
}

// predictBlock (separable, tile-wise) against predict() at every cell: the same cut-off decisions,
// only another summation order and float outputs. Stressed with cells and hinges on commensurate
// lattices and a cut-off exactly at a lattice distance (many factor products within an ulp of the
// cut-off, where a different decision would change p by ~1e-3), bias on and off, unallocated
// blocks, windows across the origin, row spans.
TEST(SparseBhmOracle, PredictBlockEqualsPointPredictions) {
  struct Case {
    he::SparseBhm::Config cfg;
    he::GridGeometry grid;
    int col0, row0, width, height;
  };
  std::vector<Case> cases;
  he::SparseBhm::Config c;
  c.block_size_hinges = 4;
  cases.push_back({c, {0.0, 0.0, 0.1, 0, 0}, -40, -37, 75, 71});  // the fused map's cells
  c.use_bias = true;
  cases.push_back({c, {-4.03, -3.97, 0.07, 0, 0}, 3, 5, 117, 100});
  // Cut-offs a hair above and below the kernel at an exact cell-to-hinge distance: 0.4375^2 +
  // 0.0625^2 for 0.125 m cells (every column alike), 0.40625^2 + 0.15625^2 for 0.0625 m cells
  // (columns differ: per-cell decisions).
  for (const double rel : {1.0 - 1e-12, 1.0 + 1e-12}) {
    for (const auto& [res, d2] : {std::pair<double, double>{0.125, 0.1953125}, {0.0625, 0.189453125}}) {
      he::SparseBhm::Config edge;
      edge.kernel_cutoff = rel * std::exp(-edge.gamma * d2);
      edge.block_size_hinges = 8;
      edge.use_bias = rel > 1.0;
      cases.push_back({edge, {0.0, 0.0, res, 0, 0}, -30, -30, 61, 59});
    }
  }
  he::SparseBhm::Config coarse = tightConfig();
  cases.push_back({coarse, {-0.5, 1.0, 0.25, 0, 0}, -20, -20, 40, 33});
  std::size_t compared = 0, unreached = 0;
  for (const Case& k : cases) {
    he::SparseBhm map(k.cfg);
    std::mt19937 rng(61);
    for (int scan = 0; scan < 3; ++scan) map.update(randomScan(rng, 300, -2.5, 2.0, -2.0, 2.5));
    map.update(randomScan(rng, 50, 6.0, 7.0, 6.0, 7.0));  // an island: blocks between stay unallocated
    const std::size_t n = static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height);
    std::vector<float> p(n, -1.0f), var(n, -1.0f), ent(n, -1.0f);
    // Row spans: some rows empty, others a part of the rectangle.
    std::vector<std::pair<int, int>> spans;
    for (int r = 0; r < k.height; ++r) {
      const int a = k.col0 + (r * 7) % (k.width / 2), b = r % 9 == 0 ? a : k.col0 + k.width - (r * 3) % 11;
      spans.emplace_back(a, b);
    }
    for (const bool use_spans : {false, true}) {
      std::fill(p.begin(), p.end(), -1.0f);
      map.predictBlock(k.grid, k.col0, k.row0, k.width, k.height, p.data(), var.data(), ent.data(),
                       use_spans ? spans.data() : nullptr);
      for (int r = 0; r < k.height; ++r) {
        for (int col = 0; col < k.width; ++col) {
          const std::size_t at = static_cast<std::size_t>(r) * static_cast<std::size_t>(k.width) + static_cast<std::size_t>(col);
          const int gc = k.col0 + col;
          if (use_spans && (gc < spans[static_cast<std::size_t>(r)].first || gc >= spans[static_cast<std::size_t>(r)].second)) {
            ASSERT_EQ(p[at], -1.0f) << "a cell outside the spans was written";
            continue;
          }
          const he::BhmPrediction ref = map.predict(k.grid.cellCentreX(gc), k.grid.cellCentreY(k.row0 + r));
          ASSERT_NEAR(p[at], ref.p_occupied, kBlockTol) << "cell " << gc << "," << k.row0 + r;
          ASSERT_NEAR(var[at], ref.variance, kBlockTol * ref.variance);
          ASSERT_NEAR(ent[at], he::binaryEntropy(ref.p_occupied), kBlockTol);
          if (ref.p_occupied == 0.5) {
            ASSERT_EQ(p[at], 0.5f);  // unseen space reads exactly the prior
            ++unreached;
          }
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(compared, 30000u);
  EXPECT_GT(unreached, 1000u);
}

// Found in review: a selection predicate that threw left stale scratch indices behind, and a
// later ordinary update then aliased hinges into the wrong unknowns.
TEST(SparseBhmInput, ThrowingSelectionLeavesTheMapUsable) {
  he::SparseBhm a, b;
  std::mt19937 rng(51);
  const auto first = randomScan(rng, 100, 0.0, 2.0, 0.0, 2.0);
  const auto second = randomScan(rng, 100, 0.0, 2.0, 0.0, 2.0);
  a.update(first);
  b.update(first);
  int calls = 0;
  EXPECT_THROW(a.update(second,
                        [&](const he::HingeIndex&) -> bool {
                          if (++calls > 20) throw std::runtime_error("selector failed");
                          return true;
                        }),
               std::runtime_error);
  EXPECT_EQ(a.scansIntegrated(), 1u);  // the failed update does not count
  a.update(second);
  b.update(second);
  for (double x = -0.5; x < 2.5; x += 0.1) {
    EXPECT_EQ(a.predict(x, 1.0).p_occupied, b.predict(x, 1.0).p_occupied) << x;
  }
}
