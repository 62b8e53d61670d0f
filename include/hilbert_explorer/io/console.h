#pragma once
/// \file console.h
/// Small helpers for command-line programs: a progress bar that draws only on a terminal, and
/// atomic file writes (no half-written outputs).

#include <cstddef>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace hilbert_explorer {

/// A one-line progress bar on stderr, redrawn at most every 1% and only when stderr is a terminal
/// (logs and CI output stay clean).
class ProgressBar {
 public:
  ProgressBar(std::string label, std::size_t total);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  /// Sets progress to `done` of `total` (extra text such as "12.3 ms/scan" is shown after it).
  void update(std::size_t done, const std::string& extra = "");
  /// Draws 100% and ends the line (idempotent; also done by the destructor).
  void finish();

 private:
  std::string label_;
  std::size_t total_;
  int last_percent_ = -1;
  bool enabled_;
  bool finished_ = false;
};

/// Writes `contents` to `path` atomically: to `path.tmp`, then renamed over `path`. Throws
/// std::runtime_error naming the file on failure (and leaves no temporary behind).
void writeFileAtomic(const std::string& path, const std::string& contents);

/// A program's output files, written all or none. add() keeps a file's bytes; reserve() hands out
/// a temporary path for a file some other code writes itself (e.g. SparseBhm::save). commit()
/// creates missing parent folders, writes every kept file to a temporary beside its destination,
/// then renames all temporaries into place; if any write fails it removes every temporary, replaces
/// nothing and throws std::runtime_error naming the file. Uncommitted temporaries are removed by
/// the destructor, so an error anywhere before commit() leaves no half-written output.
class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();
  void add(const std::string& path, std::string bytes);
  /// The temporary path to write `path`'s contents to before commit().
  std::string reserve(const std::string& path);
  void commit();

 private:
  struct Entry {
    std::string path, tmp, bytes;
    bool external = false;
  };
  std::vector<Entry> entries_;
  bool committed_ = false;
};

/// Runs a command-line program's body and turns any exception into the house error format: one
/// line "<program>: error: <what>" on stderr and exit code 1. Returns the body's exit code
/// otherwise. Usage: `int main(int argc, char** argv) { return guardedMain("x", [&] { return run(argc, argv); }); }`
int guardedMain(const char* program, const std::function<int()>& body);

}  // namespace hilbert_explorer
