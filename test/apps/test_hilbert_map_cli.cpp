// hilbert-map end to end: a small log the test writes, every output checked; bad input gives a
// one-line error and a non-zero exit, and leaves no half-written output.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "apps/cli_support.h"
#include "hilbert_explorer/io/carmen_log.h"

namespace fs = std::filesystem;
namespace he = hilbert_explorer;

namespace {

constexpr double kMinCircleAuc = 0.95;

using he::cli_test::CliRun;

CliRun runMap(const std::string& args, const fs::path& dir) { return he::cli_test::runProgram("hilbert-map", args, dir); }

class HilbertMapCli : public he::cli_test::TempDirTest {
 protected:
  HilbertMapCli() : TempDirTest("he_cli_") {}
  void SetUp() override {
    TempDirTest::SetUp();
    // A robot turning on the spot in a circular room of radius 3 m, 90 beams over 180 degrees.
    std::vector<he::LaserScan> scans;
    for (int k = 0; k < 40; ++k) {
      he::LaserScan s;
      s.T_map_sensor = {0.2 * std::cos(0.3 * k), 0.2 * std::sin(0.3 * k), 0.16 * k};
      s.angle_min_rad = -M_PI / 2;
      s.angle_increment_rad = M_PI / 90;
      s.range_max_m = 81.83;
      for (int i = 0; i < 90; ++i) {
        const double a = s.T_map_sensor.theta_rad + s.angle_min_rad + i * s.angle_increment_rad;
        const double px = s.T_map_sensor.x_m, py = s.T_map_sensor.y_m;
        const double b = px * std::cos(a) + py * std::sin(a);  // ray-circle intersection
        s.ranges_m.push_back(-b + std::sqrt(b * b - (px * px + py * py - 9.0)));
      }
      scans.push_back(s);
    }
    log_ = dir_ / "circle.log";
    std::ofstream out(log_);
    he::writeCarmenLog(out, scans);
  }
  fs::path log_;
};

}  // namespace

TEST_F(HilbertMapCli, MapsALogAndWritesEveryOutput) {
  std::ofstream(dir_ / "q.csv") << "x,y\n1,0\n2.99,0\n10,10\n";
  const fs::path out = dir_ / "out";
  const CliRun r = runMap("--carmen " + log_.string() + " --out " + out.string() + " --holdout-every 5 --save " +
                           (dir_ / "m.bhm").string() + " --query " + (dir_ / "q.csv").string(),
                       dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"occupancy.png", "variance.png", "summary.json", "query.csv"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_TRUE(fs::exists(dir_ / "m.bhm"));
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(summary["scans"], 40);
  EXPECT_EQ(summary["scans_held_out"], 8);
  EXPECT_GT(summary["training_points"].get<int>(), 1000);
  EXPECT_GT(summary["held_out"]["auc_bhm"].get<double>(), kMinCircleAuc);
  EXPECT_GT(summary["time_per_scan"]["bhm_update"]["median_ms"].get<double>(), 0.0);
  // The real-time map the run made (not one moved from): its cells and their predictions.
  EXPECT_GT(summary["realtime_map"]["fused_cells"].get<int>(), 1000);
  EXPECT_GE(summary["realtime_map"]["fused_cells"].get<int>(), summary["realtime_map"]["fused_cells_predicted"].get<int>());
  EXPECT_GT(summary["held_out"]["auc_fused_map"].get<double>(), kMinCircleAuc);
  // Query rows: inside free, wall occupied, far away unknown (exactly the prior).
  std::ifstream q(out / "query.csv");
  std::string header, row;
  std::getline(q, header);
  EXPECT_EQ(header, "x,y,p_occupied,variance");
  std::vector<double> p;
  while (std::getline(q, row)) {
    std::replace(row.begin(), row.end(), ',', ' ');
    double x, y, pr, v;
    std::istringstream(row) >> x >> y >> pr >> v;
    p.push_back(pr);
  }
  ASSERT_EQ(p.size(), 3u);
  EXPECT_LT(p[0], 0.2);
  EXPECT_GT(p[1], 0.8);
  EXPECT_EQ(p[2], 0.5);

  // Loading the saved map and querying again gives the same numbers.
  const fs::path out2 = dir_ / "out2";
  const CliRun r2 = runMap("--load " + (dir_ / "m.bhm").string() + " --out " + out2.string() + " --query " +
                            (dir_ / "q.csv").string(),
                        dir_);
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  std::ifstream a(out / "query.csv"), b(out2 / "query.csv");
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
}

TEST_F(HilbertMapCli, BadInputGivesOneLineErrorAndNonZeroExit) {
  std::ofstream(dir_ / "garbled.log") << "FLASER 3 1.0 zz 2.0 0 0 0 0 0 0 1 h 1\n";
  std::ofstream(dir_ / "bad.csv") << "x,y\n1,2\n1,oops\n";
  std::ofstream(dir_ / "notamap.bhm") << "hello";
  const std::string out = " --out " + (dir_ / "o").string();
  const struct {
    std::string args, needle;
  } cases[] = {
      {"--carmen " + (dir_ / "garbled.log").string() + out, "garbled.log:1:"},
      {"--carmen " + log_.string() + out + " --gamma -1", "gamma"},
      {"--carmen " + log_.string() + out + " --max-range 0", "max_range_m"},
      {"--carmen " + log_.string() + out + " --holdout-every 1", "holdout-every"},
      {"--carmen " + log_.string() + out + " --query " + (dir_ / "bad.csv").string(), "bad.csv:3"},
      {"--load " + (dir_ / "notamap.bhm").string() + out, "not a hilbert_explorer map"},
      {out, "--carmen"},
      // Errors found only after mapping leave nothing behind either (found in review).
      {"--carmen " + log_.string() + out + " --save /nonexistent/dir/m.bhm", "SparseBhm::save"},
      {"--carmen " + log_.string() + out + " --image-resolution 1e-9", "--image-resolution"},
      {"--carmen " + log_.string() + out + " --baselines --baseline-resolution 0", "--baseline-resolution"},
      {"--carmen " + log_.string() + out + " --holdout-blocks -0.5", "--holdout-blocks"},
      {"--carmen " + log_.string() + out + " --map-resolution 0.5", "resolution"},
      // Every scan held out (one block of 40): no map to draw (found in review).
      {"--carmen " + log_.string() + out + " --holdout-blocks 0.99", "no data"},
  };
  for (const auto& c : cases) {
    const CliRun r = runMap(c.args, dir_);
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << " -> " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "o")) << c.args;  // no output folder, no half-written files
  }
}
