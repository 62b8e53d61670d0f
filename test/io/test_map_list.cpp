// Benchmark map lists (io/map_list.h): paths resolved against the list's root, names, resolutions
// and starts read as written, every bad entry refused with a one-line error naming it; and the
// project's realistic set lists maps that exist in the shared data set.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "hilbert_explorer/io/map_list.h"
#include "test_support.h"

namespace fs = std::filesystem;
namespace he = hilbert_explorer;

namespace {

struct MapListFile : ::testing::Test {
  fs::path dir = fs::temp_directory_path() / ("he_map_list_" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir / "sub"); }
  void TearDown() override { fs::remove_all(dir); }
  std::string write(const std::string& text) const {
    const fs::path p = dir / "sub" / "list.yaml";
    std::ofstream(p) << text;
    return p.string();
  }
  std::string errorOf(const std::string& text) const {
    try {
      he::loadMapList(write(text));
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(MapListFile, ResolvesPathsAgainstTheRootAndReadsEveryField) {
  const std::string path = write("root: ../maps\nmaps:\n  - name: w\n    map: other/w.pgm\n    resolution_m: 0.1\n"
                                 "    start: [20, 30]\n  - map: real/d.yaml\n    start: [1, 2, 0.5]\n");
  const std::vector<he::MapListEntry> e = he::loadMapList(path);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].name, "w");
  EXPECT_EQ(fs::path(e[0].path), (dir / "maps" / "other" / "w.pgm").lexically_normal());
  EXPECT_EQ(e[0].resolution_m, 0.1);
  ASSERT_TRUE(e[0].start.has_value());
  EXPECT_EQ(e[0].start->x_m, 20.0);
  EXPECT_EQ(e[0].start->theta_rad, 0.0);
  EXPECT_EQ(e[1].name, "d");  // the file stem
  EXPECT_FALSE(e[1].resolution_m.has_value());
  EXPECT_EQ(e[1].start->theta_rad, 0.5);
  // --maps-root replaces the file's root.
  EXPECT_EQ(fs::path(he::loadMapList(path, "/data")[1].path), fs::path("/data/real/d.yaml"));
}

TEST_F(MapListFile, RefusesBadEntriesNamingThem) {
  EXPECT_NE(errorOf("maps: []\n").find("'maps' is empty"), std::string::npos);
  EXPECT_NE(errorOf("foo: 1\n").find("needs a list 'maps'"), std::string::npos);
  EXPECT_NE(errorOf("maps:\n  - name: a\n").find("entry 0 needs 'map"), std::string::npos);
  EXPECT_NE(errorOf("maps:\n  - map: a.png\n  - map: x/a.png\n").find("('a'): the name is used twice"), std::string::npos);
  EXPECT_NE(errorOf("maps:\n  - map: a.png\n    resolution_m: -1\n").find("resolution_m must be finite and > 0"),
            std::string::npos);
  EXPECT_NE(errorOf("maps:\n  - map: a.png\n    start: [1]\n").find("start must be [x, y]"), std::string::npos);
  EXPECT_NE(errorOf("maps:\n  - map: a.png\n    start: [1, x]\n").find("list of numbers"), std::string::npos);
  EXPECT_NE(errorOf("maps: [unclosed\n").find("not valid YAML"), std::string::npos);
  EXPECT_THROW(he::loadMapList((dir / "none.yaml").string()), std::runtime_error);
}

TEST(RealisticSet, ListsMapsOfTheSharedDataSet) {
  const std::vector<he::MapListEntry> e =
      he::loadMapList(std::string(HE_PROJECT_DATA_DIR) + "/benchmarks/realistic.yaml", std::string(HE_SHARED_DATA_DIR) + "/maps");
  ASSERT_GE(e.size(), 7u);
  HE_SKIP_UNLESS_SHARED_DATA(e.front().path);
  for (const he::MapListEntry& m : e) EXPECT_TRUE(fs::is_regular_file(m.path)) << m.name << ": " << m.path;
}

}  // namespace
