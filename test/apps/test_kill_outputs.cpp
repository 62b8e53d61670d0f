// Outputs stay whole when a program is killed: hilbert-explore (a short run with every output, the
// video too) and hilbert-map (the Intel log, saving the map) are killed with SIGKILL at seeded
// random moments, half of them while they write (just after their output folder appears), again
// and again into the same folder. After every kill each output file that exists must be complete
// (JSON parses, PNG decodes and ends with IEND, CSV rows have the header's field count, the .bt
// and the saved map load, config.yaml reads back); only this library's temporaries may be left,
// and a rerun into the folder succeeds, writes every output whole and leaves no temporary.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <functional>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include "apps/cli_support.h"
#include "hilbert_explorer/io/atomic_file.h"
#include "hilbert_explorer/mapping/occupancy_octree.h"
#include "hilbert_explorer/mapping/sparse_bhm.h"
#include "hilbert_explorer/mission/config_keys.h"
#include "test_support.h"

namespace fs = std::filesystem;
namespace he = hilbert_explorer;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::uint64_t kSeed = 20261216;
#ifdef HE_UNDER_SANITIZER
constexpr int kKills = 4;  // per program; the sanitizers make every run about 10x slower
#else
constexpr int kKills = 8;
#endif
constexpr double kWritePhaseJitterMs = 40.0;  // after the folder appears: inside the commit
constexpr double kPollMs = 0.5;

using hilbert_explorer::cli_test::slurp;

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Fields of one CSV row (RFC 4180 quotes).
std::size_t csvFields(const std::string& row) {
  std::size_t n = 1;
  bool quoted = false;
  for (const char c : row) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) ++n;
  }
  return n;
}

// "" if the file is a complete output of its kind, else what is wrong with it.
std::string incompleteness(const fs::path& p) {
  const std::string name = p.filename().string();
  const std::string bytes = slurp(p);
  try {
    if (endsWith(name, ".json")) {
      if (nlohmann::json::parse(bytes).is_discarded()) return "does not parse";
    } else if (endsWith(name, ".png") || endsWith(name, ".apng")) {
      // A PNG ends with the IEND chunk (length 0, "IEND", its CRC); an animated PNG too.
      static const std::string kIend("\0\0\0\0IEND\xae\x42\x60\x82", 12);
      if (!endsWith(bytes, kIend)) return "no IEND chunk at the end";
      if (cv::imread(p.string(), cv::IMREAD_UNCHANGED).empty()) return "OpenCV cannot decode it";
    } else if (endsWith(name, ".csv")) {
      if (bytes.empty() || bytes.back() != '\n') return "does not end with a newline";
      std::istringstream in(bytes);
      std::string header, row;
      std::getline(in, header);
      const std::size_t fields = csvFields(header);
      for (std::size_t line = 2; std::getline(in, row); ++line) {
        if (csvFields(row) != fields) return "row " + std::to_string(line) + " has " + std::to_string(csvFields(row)) + " fields";
      }
    } else if (endsWith(name, ".bt")) {
      if (he::OccupancyOctree::readBinary(p.string()).numLeafNodes() == 0) return "an empty octree";
    } else if (endsWith(name, ".bhm")) {
      if (he::SparseBhm::load(p.string()).numHinges() == 0) return "a map without hinges";
    } else if (endsWith(name, ".yaml")) {
      he::MissionConfig c;
      he::loadMissionConfigYaml(p.string(), c);
    } else {
      return "an unexpected file";
    }
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

struct FolderState {
  std::size_t outputs = 0, temporaries = 0;
  std::vector<std::string> problems;
};

FolderState inspect(const fs::path& dir) {
  FolderState s;
  if (!fs::exists(dir)) return s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    if (name.find(he::kTempSuffix) != std::string::npos) {
      ++s.temporaries;
      continue;
    }
    ++s.outputs;
    const std::string why = incompleteness(e.path());
    if (!why.empty()) s.problems.push_back(fs::relative(e.path(), dir).string() + ": " + why);
  }
  return s;
}

pid_t spawn(const std::string& program, const std::vector<std::string>& args) {
  std::vector<std::string> all{program};
  all.insert(all.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

// Exit code, or -signal.
int waitFor(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

struct Program {
  std::string binary;
  std::function<std::vector<std::string>(const fs::path& out)> args;  // a run into the folder `out`
  std::vector<std::string> expected;                                 // files a whole run writes there
};

class KilledWhileWriting : public hilbert_explorer::cli_test::TempDirTest {
 protected:
  KilledWhileWriting() : TempDirTest("he_kill_") {}

  // A whole run (timed), then kKills seeded kills into one folder, then a rerun into it.
  void killAndRerun(const Program& p, std::mt19937_64& rng) {
    const fs::path reference = dir_ / "reference";
    const fs::path out = dir_ / "killed";
    // hilbert-map --save needs its folder to exist (it is inside the output folder here).
    fs::create_directories(reference);
    fs::create_directories(out);
    const auto t0 = Clock::now();
    ASSERT_EQ(waitFor(spawn(p.binary, p.args(reference))), 0) << p.binary << " fails without a kill";
    const double whole_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    for (const std::string& f : p.expected) ASSERT_TRUE(fs::exists(reference / f)) << f;
    const FolderState whole = inspect(reference);
    EXPECT_TRUE(whole.problems.empty()) << whole.problems.front();
    EXPECT_EQ(whole.temporaries, 0u);

    const std::vector<std::string> kill_args = p.args(out);
    std::size_t killed_in_write = 0, temporaries_seen = 0;
    for (int k = 0; k < kKills; ++k) {
      const bool in_write = k % 2 == 1;
      std::uniform_real_distribution<double> any_time(0.0, whole_ms), jitter(0.0, kWritePhaseJitterMs);
      const double delay_ms = in_write ? jitter(rng) : any_time(rng);
      const fs::file_time_type spawned = fs::file_time_type::clock::now();
      const pid_t pid = spawn(p.binary, kill_args);
      const auto start = Clock::now();
      bool reaped = false;
      int rc = 0;
      if (in_write) {
        // Writing has begun when a file in the folder is newer than the spawn (the folder itself
        // appears with the commit's first temporary; on later kills it holds older files).
        const auto writing = [&] {
          std::error_code ec;
          for (fs::recursive_directory_iterator it(out, ec), end; !ec && it != end; it.increment(ec)) {
            std::error_code ec2;
            if (it->is_regular_file(ec2) && fs::last_write_time(it->path(), ec2) >= spawned && !ec2) return true;
          }
          return false;
        };
        while (!writing() && std::chrono::duration<double, std::milli>(Clock::now() - start).count() < 4.0 * whole_ms) {
          int status = 0;
          if (::waitpid(pid, &status, WNOHANG) == pid) {  // it finished first: never signal a reaped pid
            reaped = true;
            rc = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
            break;
          }
          std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(kPollMs));
        }
      }
      if (!reaped) {
        std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(delay_ms));
        ::kill(pid, SIGKILL);
        rc = waitFor(pid);
      }
      EXPECT_TRUE(rc == 0 || rc == -SIGKILL) << p.binary << ", kill " << k << ": exit " << rc;
      killed_in_write += (in_write && rc == -SIGKILL) ? 1 : 0;
      const FolderState s = inspect(out);
      temporaries_seen += s.temporaries;
      for (const std::string& why : s.problems) ADD_FAILURE() << p.binary << ", kill " << k << " at " << delay_ms << " ms: " << why;
    }
    // The seeded delays hit the write phase at least once (else this test would check nothing).
    EXPECT_GE(killed_in_write, 1u) << p.binary;
    std::cout << p.binary << ": " << kKills << " kills, " << killed_in_write << " in the write phase, " << temporaries_seen
              << " temporaries seen after them (whole run " << whole_ms << " ms)\n";

    ASSERT_EQ(waitFor(spawn(p.binary, kill_args)), 0) << p.binary << ": the rerun into the killed run's folder fails";
    for (const std::string& f : p.expected) EXPECT_TRUE(fs::exists(out / f)) << f;
    const FolderState after = inspect(out);
    for (const std::string& why : after.problems) ADD_FAILURE() << p.binary << " rerun: " << why;
    EXPECT_EQ(after.temporaries, 0u) << "the rerun removes what the killed runs left";
  }
};

TEST_F(KilledWhileWriting, HilbertExploreLeavesOnlyWholeFilesAndRerunsCleanly) {
  std::mt19937_64 rng(kSeed);
  const Program p{std::string(HE_APPS_BIN_DIR) + "/hilbert-explore",
                  [](const fs::path& out) {
                    return std::vector<std::string>{"--map", std::string(HE_PROJECT_DATA_DIR) + "/maps/rooms.yaml", "--out",
                                                    out.string(), "--planner", "nearest-frontier", "--max-time", "20",
                                                    "--snapshot-every", "3", "--video", "--quiet", "--seed", "3"};
                  },
                  {"summary.json", "coverage.csv", "trajectory.csv", "cycles.csv", "final.png", "occupancy.png", "entropy.png",
                   "frontier_dynamics.png", "map.bt", "run.apng", "config.yaml"}};
  killAndRerun(p, rng);
}

TEST_F(KilledWhileWriting, HilbertMapLeavesOnlyWholeFilesAndRerunsCleanly) {
  const std::string log = std::string(HE_SHARED_DATA_DIR) + "/logs/intel.gfs.log";
  HE_SKIP_UNLESS_SHARED_DATA(log);
  std::mt19937_64 rng(kSeed + 1);
  const Program p{std::string(HE_APPS_BIN_DIR) + "/hilbert-map",
                  [log](const fs::path& out) {
                    return std::vector<std::string>{"--carmen", log, "--out", out.string(), "--holdout-every", "10",
                                                    "--max-range", "40", "--no-return", "drop", "--save",
                                                    (out / "intel.bhm").string()};
                  },
                  {"summary.json", "occupancy.png", "variance.png", "entropy.png", "intel.bhm"}};
  killAndRerun(p, rng);
}

}  // namespace
