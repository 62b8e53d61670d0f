#include "hilbert_explorer/io/console.h"

#include <unistd.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace hilbert_explorer {

ProgressBar::ProgressBar(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), enabled_(isatty(fileno(stderr)) != 0) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(std::size_t done, const std::string& extra) {
  if (!enabled_ || finished_ || total_ == 0) return;
  const int percent = static_cast<int>(100 * std::min(done, total_) / total_);
  if (percent == last_percent_) return;
  last_percent_ = percent;
  constexpr int kWidth = 30;
  const int filled = percent * kWidth / 100;
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% %zu/%zu %s   ", label_.c_str(), filled,
               "##############################", kWidth - filled, "", percent, std::min(done, total_), total_,
               extra.c_str());
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (!enabled_ || finished_) return;
  last_percent_ = -1;
  update(total_);
  std::fprintf(stderr, "\n");
  finished_ = true;
}

void writeFileAtomic(const std::string& path, const std::string& contents) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << contents;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error("cannot write '" + path + "'");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write '" + path + "' (rename failed)");
  }
}

OutputFiles::~OutputFiles() {
  if (committed_) return;
  for (const Entry& e : entries_) std::remove(e.tmp.c_str());
}

void OutputFiles::add(const std::string& path, std::string bytes) {
  entries_.push_back({path, path + ".tmp", std::move(bytes), false});
}

std::string OutputFiles::reserve(const std::string& path) {
  entries_.push_back({path, path + ".part", {}, true});
  return entries_.back().tmp;
}

void OutputFiles::commit() {
  for (const Entry& e : entries_) {
    std::error_code ec;
    const std::filesystem::path parent = std::filesystem::path(e.path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    bool ok = !ec;
    if (ok && !e.external) {
      std::ofstream out(e.tmp, std::ios::binary | std::ios::trunc);
      out << e.bytes;
      out.flush();
      ok = static_cast<bool>(out);
    }
    if (ok && e.external) ok = std::filesystem::exists(e.tmp);
    if (!ok) {
      for (const Entry& f : entries_) std::remove(f.tmp.c_str());
      throw std::runtime_error("cannot write '" + e.path + "'");
    }
  }
  for (const Entry& e : entries_) {
    if (std::rename(e.tmp.c_str(), e.path.c_str()) != 0) {
      for (const Entry& f : entries_) std::remove(f.tmp.c_str());
      throw std::runtime_error("cannot write '" + e.path + "' (rename failed)");
    }
  }
  committed_ = true;
}

int guardedMain(const char* program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << std::endl;
    return 1;
  }
}

}  // namespace hilbert_explorer
