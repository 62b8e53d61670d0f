// Fuzz target: resultRowFromSummary (hilbert_explorer/mission/report.h), an exploration summary.json as
// hilbert-bench --collect reads it back (the JSON text is parsed first; text that is not JSON is
// what the collector reports as "not valid JSON" and is not the row reader's input).
//
// Contract: either a row with finite numbers, coverage and counts as read, whose results.csv line
// has exactly the 14 columns (fields with commas or quotes quoted); or std::runtime_error
// "fuzz/summary.json: ..." (one line).
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "hilbert_explorer/mission/report.h"

namespace he = hilbert_explorer;

namespace {
const std::string kSource = "fuzz/summary.json";

// Columns of one CSV line (RFC 4180 quoting).
std::size_t csvColumns(const std::string& line) {
  std::size_t n = 1;
  bool quoted = false;
  for (const char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) ++n;
  }
  return n;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return 0;
  he::ResultRow row;
  const auto error =
      he::fuzz::documentedError<std::runtime_error>([&] { row = he::resultRowFromSummary(j, kSource); }, kSource);
  if (error) return 0;
  HE_FUZZ_CHECK(std::isfinite(row.explorable_m2) && std::isfinite(row.final_coverage) &&
                    std::isfinite(row.cycle_ms_median) && std::isfinite(row.cycle_ms_p90),
                "non-finite number in a row");
  for (const auto& v : {row.path_m_90, row.path_m_95, row.path_m_99, row.time_s_95}) {
    HE_FUZZ_CHECK(!v || std::isfinite(*v), "non-finite optional number");
  }
  const std::string csv = he::resultsCsv({row});
  const std::size_t header_end = csv.find('\n');
  HE_FUZZ_CHECK(header_end != std::string::npos, "no header line");
  std::string body = csv.substr(header_end + 1);
  HE_FUZZ_CHECK(!body.empty() && body.back() == '\n', "the row line does not end the file");
  body.pop_back();
  HE_FUZZ_CHECK(csvColumns(body) == he::resultColumns().size(), "the results.csv row has the wrong number of columns: " + body);
  (void)he::markdownTable({row});
  return 0;
}
