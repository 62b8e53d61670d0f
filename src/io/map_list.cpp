#include "hilbert_explorer/io/map_list.h"

#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "hilbert_explorer/io/excerpt.h"

namespace hilbert_explorer {
namespace fs = std::filesystem;

std::vector<MapListEntry> loadMapList(const std::string& path, const std::string& root_override) {
  const auto fail = [&](const std::string& what) { throw std::runtime_error("map list '" + path + "': " + what); };
  if (!fs::is_regular_file(path)) fail("cannot read the file");
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    fail("not valid YAML (" + excerpt(e.what(), 80) + ")");
  }
  if (!doc.IsMap() || !doc["maps"] || !doc["maps"].IsSequence()) fail("needs a list 'maps'");
  fs::path root = fs::path(path).parent_path();
  if (!root_override.empty()) {
    root = root_override;
  } else if (doc["root"]) {
    if (!doc["root"].IsScalar()) fail("'root' must be a path");
    root = root / doc["root"].as<std::string>();
  }
  std::vector<MapListEntry> out;
  std::set<std::string> names;
  std::size_t index = 0;
  for (const YAML::Node& m : doc["maps"]) {
    const std::string where = "entry " + std::to_string(index++);
    if (!m.IsMap() || !m["map"] || !m["map"].IsScalar()) fail(where + " needs 'map: <path>'");
    MapListEntry e;
    const fs::path p(m["map"].as<std::string>());
    e.path = (p.is_absolute() ? p : root / p).lexically_normal().string();
    e.name = m["name"] ? m["name"].as<std::string>() : p.stem().string();
    const std::string named = where + " ('" + excerpt(e.name, 40) + "')";
    if (e.name.empty()) fail(where + ": 'name' is empty");
    if (!names.insert(e.name).second) fail(named + ": the name is used twice");
    try {
      if (m["resolution_m"]) {
        const double r = m["resolution_m"].as<double>();
        if (!std::isfinite(r) || r <= 0.0) fail(named + ": resolution_m must be finite and > 0");
        e.resolution_m = r;
      }
      if (m["start"]) {
        const std::vector<double> v = m["start"].as<std::vector<double>>();
        if (v.size() < 2 || v.size() > 3) fail(named + ": start must be [x, y] or [x, y, theta]");
        for (const double x : v) {
          if (!std::isfinite(x)) fail(named + ": start must be finite");
        }
        e.start = Pose2{v[0], v[1], v.size() == 3 ? v[2] : 0.0};
      }
    } catch (const YAML::Exception&) {
      fail(named + ": resolution_m must be a number and start a list of numbers");
    }
    out.push_back(std::move(e));
  }
  if (out.empty()) fail("'maps' is empty");
  return out;
}

}  // namespace hilbert_explorer
