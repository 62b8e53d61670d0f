#pragma once
// What the command-line tests share: a fixture with its own empty folder (removed after the test)
// and running one of the built programs (HE_APPS_BIN_DIR) with its output captured.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace hilbert_explorer::cli_test {

namespace fs = std::filesystem;

/// A program's exit code (-1 if it did not exit normally) and what it wrote.
struct CliRun {
  int exit_code;
  std::string out, err;
};

/// The whole file, byte for byte; "" if it cannot be read.
inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `program` from the build's apps folder with `args` (a shell command line); its stdout and
/// stderr go to stdout.txt / stderr.txt in `dir` and come back in the result.
inline CliRun runProgram(const std::string& program, const std::string& args, const fs::path& dir) {
  const std::string cmd = std::string(HE_APPS_BIN_DIR) + "/" + program + " " + args + " > " + (dir / "stdout.txt").string() +
                          " 2> " + (dir / "stderr.txt").string();
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(dir / "stdout.txt"), slurp(dir / "stderr.txt")};
}

/// A fixture whose test gets an empty folder dir_ (TempDir()/<prefix><pid>), removed afterwards.
class TempDirTest : public ::testing::Test {
 protected:
  explicit TempDirTest(const std::string& prefix) : dir_(fs::path(::testing::TempDir()) / (prefix + std::to_string(::getpid()))) {}
  void SetUp() override {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace hilbert_explorer::cli_test
