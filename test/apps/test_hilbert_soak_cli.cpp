// hilbert-soak end to end: a short soak of two rounds on the project's rooms map, every output
// checked against the others (rounds and cycles add up, first and last 10 % are windows of the
// same run); bad input gives a one-line error and a non-zero exit, and writes nothing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "apps/cli_support.h"

namespace fs = std::filesystem;

namespace {

constexpr int kScans = 600;  // a few rounds of the rooms map at 300 scans a round, seconds of CPU

using hilbert_explorer::cli_test::CliRun;

CliRun runSoak(const std::string& args, const fs::path& dir) { return hilbert_explorer::cli_test::runProgram("hilbert-soak", args, dir); }

std::size_t lines(const fs::path& file) {
  std::ifstream in(file);
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}

class HilbertSoakCli : public hilbert_explorer::cli_test::TempDirTest {
 protected:
  HilbertSoakCli() : TempDirTest("he_soak_") {}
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
