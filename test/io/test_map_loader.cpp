// Map loading: map_server's pixel semantics on hand-made images, YAML semantics and every bad-input
// case, the project's own maps, and the shared maps (skipped when ../shared/data is absent).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "test_support.h"
#include "hilbert_explorer/io/atomic_file.h"
#include "hilbert_explorer/io/map_loader.h"

namespace fs = std::filesystem;
using namespace hilbert_explorer;

namespace {

constexpr double kCoordTol = 1e-12;

// A fresh folder per test (ctest runs tests in parallel processes), removed afterwards.
struct ScratchDir {
  fs::path path;
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path = fs::temp_directory_path() / (std::string("he_test_map_loader_") + info->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path operator/(const std::string& name) const { return path / name; }
  std::string string() const { return path.string(); }
};

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

// A 1-row grey image with the given values.
cv::Mat greyRow(const std::vector<int>& values) {
  cv::Mat m(1, static_cast<int>(values.size()), CV_8UC1);
  for (std::size_t i = 0; i < values.size(); ++i) m.at<std::uint8_t>(0, static_cast<int>(i)) = static_cast<std::uint8_t>(values[i]);
  return m;
}

std::string sharedMaps() { return std::string(HE_SHARED_DATA_DIR) + "/maps"; }

using hilbert_explorer::test::errorOf;

}  // namespace

TEST(MapLoader, TrinaryThresholdsMatchMapServer) {
  // p = (255 - v) / 255: occupied iff p > 0.65 (v <= 89), free iff p < 0.196 (v >= 206).
  const LoadedMap m = mapFromImage(greyRow({0, 89, 90, 150, 205, 206, 255}), MapImageOptions());
  const std::vector<std::int8_t> expected = {100, 100, -1, -1, -1, 0, 0};
  ASSERT_EQ(m.data.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(m.data[i], expected[i]) << "pixel " << i;
}

TEST(MapLoader, NegateSwapsBlackAndWhite) {
  MapImageOptions o;
  o.negate = true;
  const LoadedMap m = mapFromImage(greyRow({0, 255, 128}), o);
  EXPECT_EQ(m.data[0], kOccupancyFree);
  EXPECT_EQ(m.data[1], kOccupancyOccupied);
  EXPECT_EQ(m.data[2], kOccupancyUnknown);
}

TEST(MapLoader, ImageRowZeroIsTheTopOfTheMap) {
  cv::Mat img(3, 4, CV_8UC1, cv::Scalar(255));
  img.at<std::uint8_t>(0, 0) = 0;  // top-left pixel
  MapImageOptions o;
  o.resolution_m = 0.5;
  o.origin = Pose2{-1.0, 2.0, 0.0};
  const LoadedMap m = mapFromImage(img, o);
  EXPECT_EQ(m.geometry.size_x, 4);
  EXPECT_EQ(m.geometry.size_y, 3);
  EXPECT_EQ(m.at(0, 2), kOccupancyOccupied);
  EXPECT_EQ(m.at(0, 0), kOccupancyFree);
  const Point2 c = m.geometry.cellCentre(0, 2);  // lower-left corner is at the origin
  EXPECT_NEAR(c.x_m, -0.75, kCoordTol);
  EXPECT_NEAR(c.y_m, 3.25, kCoordTol);
}

TEST(MapLoader, ColourChannelsAreAveraged) {
  cv::Mat img(1, 3, CV_8UC3);
  img.at<cv::Vec3b>(0, 0) = cv::Vec3b(0, 0, 255);      // red: avg 85 -> p 0.667 occupied
  img.at<cv::Vec3b>(0, 1) = cv::Vec3b(255, 255, 0);    // cyan: avg 170 -> p 0.333 unknown
  img.at<cv::Vec3b>(0, 2) = cv::Vec3b(250, 250, 250);  // free
  const LoadedMap m = mapFromImage(img, MapImageOptions());
  EXPECT_EQ(m.data[0], kOccupancyOccupied);
  EXPECT_EQ(m.data[1], kOccupancyUnknown);
  EXPECT_EQ(m.data[2], kOccupancyFree);
}

TEST(MapLoader, TrinaryAveragesAlphaInLikeMapServer) {
  cv::Mat img(1, 4, CV_8UC4);
  img.at<cv::Vec4b>(0, 0) = cv::Vec4b(127, 127, 127, 255);  // dungeon wall: avg 159 -> p 0.376 unknown
  img.at<cv::Vec4b>(0, 1) = cv::Vec4b(194, 195, 195, 255);  // dungeon floor: avg 209.75 -> free
  img.at<cv::Vec4b>(0, 2) = cv::Vec4b(255, 255, 255, 0);    // transparent white: avg 191.25 -> unknown
  img.at<cv::Vec4b>(0, 3) = cv::Vec4b(0, 0, 0, 0);          // transparent black: avg 0 -> occupied
  MapImageOptions o;
  o.detect_start_marker = false;
  const LoadedMap m = mapFromImage(img, o);
  EXPECT_EQ(m.data[0], kOccupancyUnknown);
  EXPECT_EQ(m.data[1], kOccupancyFree);
  EXPECT_EQ(m.data[2], kOccupancyUnknown);
  EXPECT_EQ(m.data[3], kOccupancyOccupied);
}

TEST(MapLoader, ScaleModeLeavesAlphaOutAndInterpolates) {
  cv::Mat img(1, 3, CV_8UC4);
  img.at<cv::Vec4b>(0, 0) = cv::Vec4b(150, 150, 150, 255);
  img.at<cv::Vec4b>(0, 1) = cv::Vec4b(150, 150, 150, 0);  // transparent in-between -> unknown
  img.at<cv::Vec4b>(0, 2) = cv::Vec4b(255, 255, 255, 0);  // still free (thresholds come first)
  MapImageOptions o;
  o.mode = MapMode::kScale;
  const LoadedMap m = mapFromImage(img, o);
  const double p = (255.0 - 150.0) / 255.0;
  EXPECT_EQ(m.data[0], static_cast<std::int8_t>(1.0 + 98.0 * (p - 0.196) / (0.65 - 0.196)));
  EXPECT_EQ(m.data[1], kOccupancyUnknown);
  EXPECT_EQ(m.data[2], kOccupancyFree);
}

TEST(MapLoader, SixteenBitImagesAreScaled) {
  cv::Mat img(1, 2, CV_16UC1);
  img.at<std::uint16_t>(0, 0) = 65535;
  img.at<std::uint16_t>(0, 1) = 0;
  const LoadedMap m = mapFromImage(img, MapImageOptions());
  EXPECT_EQ(m.data[0], kOccupancyFree);
  EXPECT_EQ(m.data[1], kOccupancyOccupied);
  // Like map_server (libpng strip_16), the high byte is kept (truncation, not rounding).
  cv::Mat edge(1, 2, CV_16UC1);
  edge.at<std::uint16_t>(0, 0) = 0xCE00;  // 206: free (p = 0.192 < 0.196)
  edge.at<std::uint16_t>(0, 1) = 0xCDFF;  // 205: unknown (rounding would make it 206: free)
  const LoadedMap e = mapFromImage(edge, MapImageOptions());
  EXPECT_EQ(e.data[0], kOccupancyFree);
  EXPECT_EQ(e.data[1], kOccupancyUnknown);
}

TEST(MapLoader, ScaleModeWithEqualThresholdsIsDefined) {
  MapImageOptions o;
  o.mode = MapMode::kScale;
  o.occupied_thresh = o.free_thresh = 155.0 / 255.0;
  const LoadedMap m = mapFromImage(greyRow({100, 0, 255}), o);  // p = 155/255 exactly at both thresholds
  EXPECT_EQ(m.data[0], 99);
  EXPECT_EQ(m.data[1], kOccupancyOccupied);
  EXPECT_EQ(m.data[2], kOccupancyFree);
}

TEST(MapLoader, YellowMarkerBecomesFreeAndGivesTheStart) {
  // A dungeon-style RGBA map: grey 127 everywhere, a 195 room, a 4 x 4 yellow patch in it.
  cv::Mat img(20, 30, CV_8UC4, cv::Scalar(127, 127, 127, 255));
  img(cv::Rect(5, 5, 20, 10)).setTo(cv::Scalar(194, 195, 195, 255));
  img(cv::Rect(10, 8, 4, 4)).setTo(cv::Scalar(0, 216, 255, 255));  // BGRA of RGB (255, 216, 0)
  MapImageOptions o;
  o.resolution_m = 0.1;
  const LoadedMap m = mapFromImage(img, o);
  EXPECT_EQ(m.marker_cells, 16u);
  ASSERT_TRUE(m.start.has_value());
  EXPECT_EQ(m.start_source, "marker");
  // Centroid of columns 10..13, rows 8..11 -> x = 1.2, y = (20 - 10) * 0.1 = 1.0.
  EXPECT_NEAR(m.start->x_m, 1.2, 1e-9);
  EXPECT_NEAR(m.start->y_m, 1.0, 1e-9);
  EXPECT_EQ(m.at(12, 10), kOccupancyFree);
  EXPECT_EQ(m.at(0, 0), kOccupancyUnknown);  // wall grey reads as unknown, as in map_server

  o.detect_start_marker = false;
  const LoadedMap plain = mapFromImage(img, o);
  EXPECT_FALSE(plain.start.has_value());
  EXPECT_EQ(plain.at(12, 10), kOccupancyUnknown);
}

TEST(MapLoader, ExplicitStartOverridesTheMarker) {
  cv::Mat img(10, 10, CV_8UC3, cv::Scalar(195, 195, 195));
  img(cv::Rect(2, 2, 2, 2)).setTo(cv::Scalar(0, 216, 255));
  MapImageOptions o;
  o.start = Pose2{0.3, 0.4, 1.0};
  const LoadedMap m = mapFromImage(img, o);
  EXPECT_EQ(m.start_source, "options");
  EXPECT_DOUBLE_EQ(m.start->theta_rad, 1.0);
  EXPECT_EQ(m.marker_cells, 4u);
}

TEST(MapLoader, YamlSemanticsOnAHandMadeMap) {
  const ScratchDir dir;
  fs::create_directories(dir / "img");
  cv::Mat img(4, 6, CV_8UC1, cv::Scalar(254));
  img.at<std::uint8_t>(0, 5) = 0;    // top-right occupied
  img.at<std::uint8_t>(3, 0) = 205;  // bottom-left unknown (map_saver's grey)
  ASSERT_TRUE(cv::imwrite((dir / "img" / "tiny.pgm").string(), img));
  writeText(dir / "tiny.yaml",
            "image: img/tiny.pgm\nresolution: 0.25\norigin: [1.0, -2.0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\nstart: [1.5, -1.5, 0.5]\nsome_other_key: 3\n");
  const LoadedMap m = loadMapYaml((dir / "tiny.yaml").string());
  EXPECT_TRUE(m.warnings.empty());
  EXPECT_EQ(m.image_path, (dir / "img" / "tiny.pgm").string());
  EXPECT_DOUBLE_EQ(m.geometry.resolution_m, 0.25);
  EXPECT_DOUBLE_EQ(m.geometry.origin_x_m, 1.0);
  EXPECT_DOUBLE_EQ(m.geometry.origin_y_m, -2.0);
  EXPECT_EQ(m.at(5, 3), kOccupancyOccupied);
  EXPECT_EQ(m.at(0, 0), kOccupancyUnknown);
  EXPECT_EQ(m.at(1, 1), kOccupancyFree);
  ASSERT_TRUE(m.start.has_value());
  EXPECT_EQ(m.start_source, "yaml");
  EXPECT_DOUBLE_EQ(m.start->theta_rad, 0.5);
  // Same through loadMap's dispatch; negate as a bool.
  writeText(dir / "neg.yml", "image: img/tiny.pgm\nresolution: 0.25\norigin: [0, 0, 0]\nnegate: true\n"
                             "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const LoadedMap n = loadMap((dir / "neg.yml").string());
  EXPECT_EQ(n.at(5, 3), kOccupancyFree);
  EXPECT_EQ(n.at(1, 1), kOccupancyOccupied);
}

TEST(MapLoader, YamlOriginYawRotatesTheGrid) {
  const ScratchDir dir;
  ASSERT_TRUE(cv::imwrite((dir / "m.png").string(), cv::Mat(2, 2, CV_8UC1, cv::Scalar(255))));
  writeText(dir / "m.yaml", "image: m.png\nresolution: 1.0\norigin: [1.0, 1.0, 1.5707963267948966]\nnegate: 0\n"
                            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const LoadedMap m = loadMapYaml((dir / "m.yaml").string());
  EXPECT_DOUBLE_EQ(m.origin_yaw_rad, 1.5707963267948966);
  // Grid +x points along map +y: the grid point (2, 1) is the map point (1, 2).
  const Point2 p = m.gridToMap({2.0, 1.0});
  EXPECT_NEAR(p.x_m, 1.0, 1e-12);
  EXPECT_NEAR(p.y_m, 2.0, 1e-12);
  const Point2 q = m.mapToGrid(p);
  EXPECT_NEAR(q.x_m, 2.0, 1e-12);
  EXPECT_NEAR(q.y_m, 1.0, 1e-12);
}

TEST(MapLoader, YamlMissingMapServerKeysWarnAndDefault) {
  const ScratchDir dir;
  ASSERT_TRUE(cv::imwrite((dir / "m.png").string(), cv::Mat(2, 2, CV_8UC1, cv::Scalar(255))));
  writeText(dir / "m.yaml", "image: m.png\nresolution: 0.1\n");
  const LoadedMap m = loadMapYaml((dir / "m.yaml").string());
  EXPECT_EQ(m.warnings.size(), 4u);  // origin, negate, occupied_thresh, free_thresh
  EXPECT_DOUBLE_EQ(m.geometry.origin_x_m, 0.0);
  EXPECT_EQ(m.data[0], kOccupancyFree);
}

TEST(MapLoader, BadYamlFilesGiveOneLineErrors) {
  const ScratchDir dir;
  ASSERT_TRUE(cv::imwrite((dir / "m.png").string(), cv::Mat(2, 2, CV_8UC1, cv::Scalar(255))));
  writeText(dir / "notimage.png", "this is not a PNG file\n");
  writeText(dir / "empty.png", "");
  const std::string thr = "negate: 0\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  struct Case {
    std::string name, yaml, expect;
  };
  const std::vector<Case> cases = {
      {"no_image.yaml", "resolution: 0.1\n" + thr, "missing 'image'"},
      {"zero_res.yaml", "image: m.png\nresolution: 0\n" + thr, "'resolution' must be > 0"},
      {"neg_res.yaml", "image: m.png\nresolution: -0.05\n" + thr, "'resolution' must be > 0"},
      {"no_res.yaml", "image: m.png\n" + thr, "missing 'resolution'"},
      {"text_res.yaml", "image: m.png\nresolution: fine\n" + thr, "'resolution' is not a number"},
      {"bad_origin.yaml", "image: m.png\nresolution: 0.1\norigin: [0, 0]\n", "'origin' must be a list of 3 numbers"},
      {"raw.yaml", "image: m.png\nresolution: 0.1\nmode: raw\n" + thr, "mode 'raw'"},
      {"odd_mode.yaml", "image: m.png\nresolution: 0.1\nmode: fancy\n" + thr, "invalid mode 'fancy'"},
      {"thresh.yaml", "image: m.png\nresolution: 0.1\nnegate: 0\norigin: [0,0,0]\noccupied_thresh: 0.2\nfree_thresh: 0.5\n",
       "free_thresh"},
      {"syntax.yaml", "image: [m.png\nresolution: 0.1\n", "parse error"},
      {"scalar.yaml", "just a string\n", "not a YAML mapping"},
      {"missing_img.yaml", "image: nothere.png\nresolution: 0.1\n" + thr, "does not exist"},
      {"not_img.yaml", "image: notimage.png\nresolution: 0.1\n" + thr, "not an image"},
      {"empty_img.yaml", "image: empty.png\nresolution: 0.1\n" + thr, "is empty"},
      {"far_origin.yaml", "image: m.png\nresolution: 0.1\norigin: [1e300, 0, 0]\n", "within 1e9 m of 0 (kMaxMapOriginM) (got 1e+300)"},
  };
  for (const Case& c : cases) {
    writeText(dir / c.name, c.yaml);
    const std::string err = errorOf([&] { loadMapYaml((dir / c.name).string()); });
    EXPECT_NE(err.find(c.expect), std::string::npos) << c.name << ": got '" << err << "'";
    EXPECT_EQ(err.find('\n'), std::string::npos) << c.name << ": not one line: " << err;
  }
  const std::string missing = errorOf([&] { loadMapYaml((dir / "nope.yaml").string()); });
  EXPECT_NE(missing.find("does not exist"), std::string::npos) << missing;
}

TEST(MapLoader, TruncatedImagesAreRefusedBeforeDecoding) {
  // A cut file is named as such in one line, and no decoder prints its own (libpng's "Read
  // Error" came before the error).
  const ScratchDir dir;
  cv::Mat img(64, 48, CV_8UC1);
  cv::randu(img, 0, 256);
  for (const std::string ext : {".png", ".pgm", ".jpg"}) {
    const fs::path whole = dir / ("whole" + ext), cut = dir / ("cut" + ext);
    ASSERT_TRUE(cv::imwrite(whole.string(), img));
    std::ifstream in(whole, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    EXPECT_EQ(errorOf([&] { loadMapImage(whole.string(), MapImageOptions()); }), "") << ext;
    testing::internal::CaptureStderr();
    const std::string err = errorOf([&] { loadMapImage(cut.string(), MapImageOptions()); });
    const std::string printed = testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("is truncated"), std::string::npos) << ext << ": " << err;
    EXPECT_EQ(err.find('\n'), std::string::npos) << err;
    EXPECT_EQ(printed, "") << ext;
  }
}

TEST(MapLoader, YamlFromAStreamNamesTheGivenPath) {
  // The file need not exist: the name is only used in messages and to resolve the image.
  std::istringstream ok("image: img/m.pgm\nresolution: 0.5\norigin: [1, 2, 0]\nnegate: 1\n"
                        "occupied_thresh: 0.7\nfree_thresh: 0.2\n");
  const MapYaml y = parseMapYaml(ok, "/some/dir/m.yaml");
  EXPECT_EQ(y.image_path, "/some/dir/img/m.pgm");
  EXPECT_DOUBLE_EQ(y.options.resolution_m, 0.5);
  EXPECT_DOUBLE_EQ(y.options.origin.y_m, 2.0);
  EXPECT_TRUE(y.options.negate);
  EXPECT_TRUE(y.warnings.empty());
  std::istringstream bad("image: m.pgm\nresolution: -1\n");
  const std::string err = errorOf([&] { parseMapYaml(bad, "streamed.yaml"); });
  EXPECT_NE(err.find("map YAML 'streamed.yaml': 'resolution' must be > 0"), std::string::npos) << err;
}

// Fuzzing finding: yaml-cpp quotes the character it choked on, here a newline, and the message
// was two lines. Control characters are escaped, long values cut.
TEST(MapLoader, YamlParseErrorsAndEchoedValuesStayOnOneLine) {
  std::istringstream bad_escape(std::string("\xff\0\n", 3));
  const std::string err = errorOf([&] { parseMapYaml(bad_escape, "b.yaml"); });
  EXPECT_NE(err.find("map YAML 'b.yaml': parse error"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << err;
  std::istringstream long_mode("image: m.png\nresolution: 1\nmode: \"" + std::string(3000, 'q') + "\\nx\"\n");
  const std::string mode_err = errorOf([&] { parseMapYaml(long_mode, "m.yaml"); });
  EXPECT_NE(mode_err.find("invalid mode 'qqq"), std::string::npos) << mode_err;
  EXPECT_LT(mode_err.size(), 150u) << mode_err;
}

// A header claiming 1e5 x 1e5 px (a few bytes of file) must not make the loader allocate: the
// size is read from PNG, PNM and BMP headers and refused before decoding.
TEST(MapLoader, HugeImagesAreRefusedBeforeDecoding) {
  const ScratchDir dir;
  const auto beBytes = [](std::uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
  };
  const auto leBytes = [](std::uint32_t v) {
    return std::string{static_cast<char>(v), static_cast<char>(v >> 8), static_cast<char>(v >> 16), static_cast<char>(v >> 24)};
  };
  struct Case {
    std::string name, bytes, size;
  };
  const std::vector<Case> cases = {
      {"huge.pgm", "P5\n# a comment\n100000 100000\n255\n" + std::string(64, 'a'), "100000 x 100000 px"},
      {"wide.ppm", "P6 200000000 1 255\n" + std::string(64, 'a'), "200000000 x 1 px"},
      {"huge.png", std::string("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR", 16) + beBytes(20000) + beBytes(20000) + std::string(20, '\0'),
       "20000 x 20000 px"},
      {"huge.bmp", "BM" + std::string(12, '\0') + leBytes(40) + leBytes(12000) + leBytes(static_cast<std::uint32_t>(-12000)) +
                       std::string(40, '\0'),
       "12000 x 12000 px"},
  };
  for (const Case& c : cases) {
    writeText(dir / c.name, c.bytes);
    const std::string err = errorOf([&] { loadMapImage((dir / c.name).string(), MapImageOptions{}); });
    EXPECT_NE(err.find(c.size + ", more than the limit of 100000000"), std::string::npos) << c.name << ": " << err;
  }
  // In memory too: a matrix header over a single byte, so mapFromImage must refuse it before it
  // reads a pixel (the sanitizer build would catch a read).
  std::uint8_t pixel = 0;
  const cv::Mat big(20000, 20000, CV_8UC1, &pixel);
  const std::string err = errorOf([&] { mapFromImage(big, MapImageOptions{}, "big"); });
  EXPECT_NE(err.find("map image 'big' is 20000 x 20000 px"), std::string::npos) << err;
  // At the limit's side, a real image still loads.
  ASSERT_TRUE(cv::imwrite((dir / "ok.png").string(), cv::Mat(3, 2, CV_8UC1, cv::Scalar(255))));
  EXPECT_EQ(loadMapImage((dir / "ok.png").string(), MapImageOptions{}).data.size(), 6u);
}

TEST(MapLoader, BareImageWithOptions) {
  const ScratchDir dir;
  cv::Mat img(10, 20, CV_8UC1, cv::Scalar(255));
  img.row(0).setTo(0);
  ASSERT_TRUE(cv::imwrite((dir / "plan.png").string(), img));
  MapImageOptions o;
  o.resolution_m = 0.2;
  const LoadedMap m = loadMap((dir / "plan.png").string(), o);
  EXPECT_DOUBLE_EQ(m.geometry.widthM(), 4.0);
  EXPECT_EQ(m.at(3, 9), kOccupancyOccupied);
  o.resolution_m = 0.0;
  const std::string err = errorOf([&] { loadMapImage((dir / "plan.png").string(), o); });
  EXPECT_NE(err.find("MapImageOptions::resolution_m"), std::string::npos) << err;
  EXPECT_THROW(loadMapImage((dir / "plan.png").string(), o), std::invalid_argument);
  EXPECT_THROW(loadMapImage((dir / "missing.png").string(), MapImageOptions()), std::runtime_error);
  EXPECT_THROW(loadMapImage(dir.string(), MapImageOptions()), std::runtime_error);  // a folder
}

TEST(MapLoader, JpegLoads) {
  const ScratchDir dir;
  cv::Mat img(40, 40, CV_8UC3, cv::Scalar(255, 255, 255));
  img(cv::Rect(0, 0, 40, 10)).setTo(cv::Scalar(0, 0, 0));
  ASSERT_TRUE(cv::imwrite((dir / "plan.jpg").string(), img));
  const LoadedMap m = loadMapImage((dir / "plan.jpg").string(), MapImageOptions());
  EXPECT_EQ(m.at(20, 35), kOccupancyOccupied);  // image row 4
  EXPECT_EQ(m.at(20, 10), kOccupancyFree);      // image row 29
}

TEST(MapLoader, SaveThenLoadRoundTrips) {
  const ScratchDir dir;
  LoadedMap m = mapFromImage(greyRow({0, 100, 255, 255}), MapImageOptions());
  m.geometry.origin_x_m = 2.5;
  m.start = Pose2{3.0, 0.02, 0.25};
  saveMapYaml(m, (dir / "out.yaml").string(), "out.pgm");
  const LoadedMap r = loadMapYaml((dir / "out.yaml").string());
  EXPECT_EQ(r.data, m.data);
  EXPECT_DOUBLE_EQ(r.geometry.origin_x_m, 2.5);
  ASSERT_TRUE(r.start.has_value());
  EXPECT_DOUBLE_EQ(r.start->x_m, 3.0);
  EXPECT_FALSE(fs::exists(dir / (std::string("out.yaml") + kTempSuffix)));
}

TEST(MapLoader, ProjectMapsLoad) {
  const std::string dir = HE_PROJECT_DATA_DIR "/maps";
  const LoadedMap office = loadMapYaml(dir + "/office.yaml");
  EXPECT_TRUE(office.warnings.empty());
  EXPECT_EQ(office.geometry.size_x, 580);
  EXPECT_EQ(office.geometry.size_y, 380);
  EXPECT_DOUBLE_EQ(office.geometry.resolution_m, 0.05);
  ASSERT_TRUE(office.start.has_value());
  const LoadedMap maze = loadMapYaml(dir + "/maze.yaml");
  EXPECT_EQ(maze.geometry.size_x, 120);
  ASSERT_TRUE(maze.start.has_value());
}

TEST(MapLoader, SharedDungeonMapsLoadWithTheirMarker) {
  const std::string dir = sharedMaps() + "/dungeon";
  HE_SKIP_UNLESS_SHARED_DATA(dir);
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".png") continue;
    MapImageOptions o;
    o.resolution_m = 0.1;
    const LoadedMap m = loadMapImage(entry.path().string(), o);
    SCOPED_TRACE(entry.path().string());
    EXPECT_EQ(m.geometry.size_x, 640);
    EXPECT_EQ(m.geometry.size_y, 480);
    EXPECT_GT(m.marker_cells, 0u);
    ASSERT_TRUE(m.start.has_value());
    EXPECT_EQ(m.at(m.geometry.cellX(m.start->x_m), m.geometry.cellY(m.start->y_m)), kOccupancyFree);
    ++count;
  }
  EXPECT_EQ(count, 30);
}

TEST(MapLoader, SharedFloorPlansLoad) {
  const std::string dir = sharedMaps() + "/other";
  HE_SKIP_UNLESS_SHARED_DATA(dir);
  struct Expect {
    std::string file;
    int w, h;
  };
  for (const Expect& e : std::vector<Expect>{{"willow-full.pgm", 540, 587},
                                             {"autolab.png", 809, 689},
                                             {"cave.png", 500, 500},
                                             {"hospital_section.png", 1086, 443},
                                             {"pareto_mcts_cave.pgm", 100, 100}}) {
    MapImageOptions o;
    o.resolution_m = 0.1;
    const LoadedMap m = loadMapImage(dir + "/" + e.file, o);
    EXPECT_EQ(m.geometry.size_x, e.w) << e.file;
    EXPECT_EQ(m.geometry.size_y, e.h) << e.file;
    std::size_t occupied = 0, free_cells = 0;
    for (auto v : m.data) {
      occupied += v == kOccupancyOccupied;
      free_cells += v == kOccupancyFree;
    }
    EXPECT_GT(occupied, 0u) << e.file;
    EXPECT_GT(free_cells, occupied) << e.file;
    EXPECT_FALSE(m.start.has_value()) << e.file;
  }
}
