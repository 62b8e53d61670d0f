// hilbert-soak end to end: a short soak of two rounds on the project's rooms map, every output
// checked against the others (rounds and cycles add up, first and last 10 % are windows of the
// same run); bad input gives a one-line error and a non-zero exit, and writes nothing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

constexpr int kScans = 600;  // a few rounds of the rooms map at 300 scans a round, seconds of CPU

struct CliRun {
  int exit_code;
  std::string err;
};

CliRun runSoak(const std::string& args, const fs::path& dir) {
  const std::string err_file = (dir / "stderr.txt").string();
  const std::string cmd = std::string(HE_APPS_BIN_DIR) + "/hilbert-soak " + args + " > " + (dir / "stdout.txt").string() +
                          " 2> " + err_file;
  const int rc = std::system(cmd.c_str());
  std::ifstream in(err_file);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ss.str()};
}

std::size_t lines(const fs::path& file) {
  std::ifstream in(file);
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}

class HilbertSoakCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("he_soak_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

TEST_F(HilbertSoakCli, RunsRoundsUntilTheScansAndWritesEveryOutput) {
  const fs::path out = dir_ / "soak";
  const CliRun r = runSoak("--map " + std::string(HE_PROJECT_DATA_DIR) + "/maps/rooms.yaml --out " + out.string() + " --scans " +
                               std::to_string(kScans) + " --round-scans 300 --planner nearest-frontier --quiet",
                           dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out / "soak.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["scans"], kScans);
  EXPECT_EQ(j["rounds"], 2);
  EXPECT_EQ(j["stopped_by"], "scans");
  EXPECT_EQ(j["collisions"], 0);
  ASSERT_EQ(j["per_round"].size(), 2u);
  EXPECT_EQ(j["per_round"][0]["seed"].get<int>() + 1, j["per_round"][1]["seed"].get<int>());  // seed + round
  EXPECT_EQ(j["per_round"][0]["scans"].get<int>() + j["per_round"][1]["scans"].get<int>(), kScans);
  // One CSV row per round and per cycle, below a header.
  EXPECT_EQ(lines(out / "soak_rounds.csv"), 3u);
  EXPECT_EQ(lines(out / "soak_cycles.csv"), j["cycles"].get<std::size_t>() + 1);
  for (const char* w : {"first_10pct", "last_10pct"}) {
    EXPECT_GT(j[w]["cycles"].get<int>(), 0) << w;
    EXPECT_GT(j[w]["cycle_ms_median"].get<double>(), 0.0) << w;
    EXPECT_GT(j[w]["rss_mib_max"].get<double>(), 0.0) << w;
  }
}

TEST_F(HilbertSoakCli, BadInputGivesOneLineErrorAndWritesNothing) {
  const fs::path out = dir_ / "bad";
  for (const std::string& args : {"--map /nonexistent.yaml --out " + out.string(),
                                 "--map " + std::string(HE_PROJECT_DATA_DIR) + "/maps/rooms.yaml --out " + out.string() + " --scans 0",
                                 "--map " + std::string(HE_PROJECT_DATA_DIR) + "/maps/rooms.yaml --out " + out.string() + " --max-wall nan"}) {
    const CliRun r = runSoak(args, dir_);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_NE(r.err.find("hilbert-soak"), std::string::npos) << r.err;
    EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out / "soak.json")) << args;
  }
}
