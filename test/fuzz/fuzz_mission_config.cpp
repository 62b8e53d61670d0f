// Fuzz target: loadMissionConfigYamlString (mission/config_keys.h), the YAML settings files of
// hilbert-explore --config, hilbert-bench --config (planner, map, explorer, laser settings).
//
// Contract: either the settings load and the config validates, prints (missionConfigYaml) and
// reads back to exactly the same value of every setting; or std::runtime_error
// "config 'fuzz.yaml': ..." (one line).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "hilbert_explorer/mission/config_keys.h"

namespace he = hilbert_explorer;

namespace {
const std::string kName = "fuzz.yaml";
const std::string kPrefix = "config '" + kName + "'";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  he::MissionConfig c;
  const auto error =
      he::fuzz::documentedError<std::runtime_error>([&] { he::loadMissionConfigYamlString(text, kName, c); }, kPrefix);
  if (error) return 0;
  const auto invalid = he::fuzz::documentedError<>([&] { c.validate(); }, "");
  HE_FUZZ_CHECK(!invalid, "a loaded config does not validate: " + invalid.value_or(""));
  const std::string printed = he::missionConfigYaml(c);
  he::MissionConfig back;
  const auto reread = he::fuzz::documentedError<>([&] { he::loadMissionConfigYamlString(printed, "printed", back); }, "");
  HE_FUZZ_CHECK(!reread, "the printed config does not read back: " + reread.value_or(""));
  for (const he::ConfigKey& k : he::missionConfigKeys()) {
    HE_FUZZ_CHECK(k.get(c) == k.get(back), "setting '" + k.name + "' changed on the round trip");
  }
  return 0;
}
