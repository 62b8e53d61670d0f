// hilbert-explore end to end: a short exploration of the project's rooms map writes every output
// (summary keys, CSVs, pictures, a .bt that OctoMap reads, a config that reads back); bad input
// gives a one-line error, a non-zero exit, and no output folder.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "hilbert_explorer/mapping/occupancy_octree.h"
#include "apps/cli_support.h"
#include "hilbert_explorer/mission/config_keys.h"

namespace fs = std::filesystem;
namespace he = hilbert_explorer;

namespace {

using he::cli_test::CliRun;
using he::cli_test::slurp;

class HilbertExploreCli : public he::cli_test::TempDirTest {
 protected:
  HilbertExploreCli() : TempDirTest("he_explore_cli_") {}
  CliRun run(const std::string& args, const std::string& program = "hilbert-explore") const {
    return he::cli_test::runProgram(program, args, dir_);
  }
  const std::string rooms_ = std::string(HE_PROJECT_DATA_DIR) + "/maps/rooms.yaml";
};

TEST_F(HilbertExploreCli, AShortExplorationWritesEveryOutput) {
  const fs::path out = dir_ / "out";
  const CliRun r = run("--map " + rooms_ + " --out " + out.string() +
                       " --planner nearest-frontier --max-time 25 --snapshot-every 5 --video --quiet --seed 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"summary.json", "coverage.csv", "trajectory.csv", "cycles.csv", "final.png", "occupancy.png",
                        "entropy.png", "frontier_dynamics.png", "map.bt", "run.apng", "config.yaml"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const nlohmann::json s = nlohmann::json::parse(slurp(out / "summary.json"));
  for (const char* k : {"map", "planner", "seed", "explorable_m2", "final_coverage", "path_m_90", "path_m_95", "path_m_99",
                        "time_s_95", "collisions", "cycle_ms_median", "cycle_ms_p90", "plan_ms_median", "plan_ms_p90",
                        "steps", "stop_reason", "path_m", "time_s"}) {
    EXPECT_TRUE(s.contains(k)) << k;
  }
  EXPECT_EQ(s["planner"], "nearest-frontier");
  EXPECT_EQ(s["map"], "rooms");
  EXPECT_EQ(s["seed"], 2);
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GT(s["final_coverage"].get<double>(), 0.3);
  // CPU time of a cycle: positive, and (one thread) no more than its wall time plus clock slack.
  EXPECT_GT(s["cycle_cpu_ms_median"].get<double>(), 0.0);
  EXPECT_LE(s["cycle_cpu_ms_median"].get<double>(), 1.05 * s["cycle_ms_median"].get<double>() + 0.5);
  EXPECT_EQ(nlohmann::json::parse(r.out)["steps"], s["steps"]);  // the summary is printed too
  EXPECT_TRUE(r.err.empty()) << r.err;                             // and nothing else
  EXPECT_NE(slurp(out / "coverage.csv").find("time_s,path_m,coverage,map_entropy_nats"), std::string::npos);
  const cv::Mat fig = cv::imread((out / "final.png").string());
  EXPECT_GT(fig.cols, 600);
  EXPECT_FALSE(fs::is_empty(out / "snapshots"));
  EXPECT_GT(he::OccupancyOctree::readBinary((out / "map.bt").string()).occupiedVoxels().size(), 100u);
  he::MissionConfig c;
  he::loadMissionConfigYaml((out / "config.yaml").string(), c);  // what it ran with, readable back
  EXPECT_EQ(c.planner, "nearest-frontier");
}

TEST_F(HilbertExploreCli, BadInputGivesOneLineErrorAndNoOutput) {
  const fs::path out = dir_ / "o";
  std::ofstream(dir_ / "black.pgm") << "P2\n4 4\n255\n0 0 0 0\n0 0 0 0\n0 0 0 0\n0 0 0 0\n";
  std::ofstream(dir_ / "typo.yaml") << "mcts:\n  iteratons: 10\n";
  std::ofstream(dir_ / "afile") << "not a folder";
  const struct {
    std::string args, needle;
  } cases[] = {
      {"--map /nonexistent/map.yaml --out " + out.string(), "does not exist"},
      {"--map " + rooms_ + " --out " + out.string() + " --start 0.05,0.05", "inside a wall"},
      {"--map " + rooms_ + " --out " + out.string() + " --start 100,100", "outside the map"},
      {"--map " + rooms_ + " --out " + out.string() + " --planner teleport", "unknown planner 'teleport'"},
      {"--map " + rooms_ + " --out " + (dir_ / "afile" / "x").string(), "cannot write"},
      {"--map " + (dir_ / "black.pgm").string() + " --out " + out.string(), "fits"},
      {"--map " + rooms_ + " --out " + out.string() + " --config " + (dir_ / "typo.yaml").string(), "mcts.iteratons"},
      {"--map " + rooms_ + " --out " + out.string() + " --noise -1", "range_noise_stddev_m"},
      {"--map " + rooms_ + " --out " + out.string() + " --start 1,x", "--start"},
      {"--out " + out.string(), "--map"},
      {"--map " + rooms_ + " --out " + out.string() + " --seed -1", "--seed: must be a whole number >= 0 (got '-1')"},
      {"--map " + rooms_ + " --out " + out.string() + " --bogus", "hilbert-explore: error: "},
  };
  for (const auto& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << " -> " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

TEST_F(HilbertExploreCli, PrintConfigListsEverySetting) {
  const CliRun r = run("--print-config --planner explore-lite");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("planner: explore-lite"), std::string::npos);
  EXPECT_NE(r.out.find("iterations: 1000"), std::string::npos);
}

// "Command-line values override the file" for every option, and an option not given keeps the
// file's value: the mission options are laid over the --config file, not bound into the config
// before it is read (which let a file's seed beat --seed).
TEST_F(HilbertExploreCli, CommandLineOverridesTheConfigFileAndOnlyWhatIsGiven) {
  const fs::path file = dir_ / "settings.yaml";
  std::ofstream(file) << "seed: 7\nmax_time_s: 100\ncoverage_target: 0.5\nlaser:\n  range_noise_stddev_m: 0.02\n";
  const auto settings = [&](const std::string& args, const std::string& program = "hilbert-explore") {
    const CliRun r = run("--print-config --config " + file.string() + " " + args, program);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    he::MissionConfig c;
    he::loadMissionConfigYamlString(r.out, "printed", c);
    return c;
  };
  const he::MissionConfig from_file = settings("");
  EXPECT_EQ(from_file.seed, 7u);
  EXPECT_DOUBLE_EQ(from_file.max_time_s, 100.0);
  EXPECT_DOUBLE_EQ(from_file.coverage_target, 0.5);
  EXPECT_DOUBLE_EQ(from_file.sim.scanner.range_noise_stddev_m, 0.02);

  const he::MissionConfig over = settings("--seed 3 --max-time 20 --noise 0.01 --pose-jitter 0.05");
  EXPECT_EQ(over.seed, 3u);
  EXPECT_DOUBLE_EQ(over.max_time_s, 20.0);
  EXPECT_DOUBLE_EQ(over.sim.scanner.range_noise_stddev_m, 0.01);
  EXPECT_DOUBLE_EQ(over.faults.pose_jitter_m, 0.05);
  EXPECT_DOUBLE_EQ(over.coverage_target, 0.5);  // not given: the file's

  // hilbert-bench hands each run exactly the options it was given, after the run's own seed.
  const CliRun jobs = run("--maps " + rooms_ + " --planners nearest-frontier --out " + (dir_ / "bench").string() +
                              " --config " + file.string() + " --noise 0.01 --emit-jobs",
                          "hilbert-bench");
  ASSERT_EQ(jobs.exit_code, 0) << jobs.err;
  EXPECT_NE(jobs.out.find("--seed 1 "), std::string::npos) << jobs.out;
  EXPECT_NE(jobs.out.find("--config " + file.string()), std::string::npos) << jobs.out;
  EXPECT_NE(jobs.out.find("--noise 0.01"), std::string::npos) << jobs.out;
  EXPECT_EQ(jobs.out.find("--max-time"), std::string::npos) << jobs.out;  // not given: the file decides
  EXPECT_EQ(jobs.out.find("--dropout"), std::string::npos) << jobs.out;
}

}  // namespace
