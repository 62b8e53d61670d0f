#include "hilbert_explorer/io/map_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "hilbert_explorer/config_check.h"
#include "hilbert_explorer/io/atomic_file.h"
#include "hilbert_explorer/io/excerpt.h"
#include "hilbert_explorer/io/image_file.h"

namespace hilbert_explorer {
namespace {

namespace fs = std::filesystem;

std::string num(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

[[noreturn]] void yamlError(const std::string& path, const std::string& what) {
  throw std::runtime_error("map YAML '" + path + "': " + what);
}

double yamlNumber(const YAML::Node& node, const std::string& key, const std::string& path) {
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v)) yamlError(path, "'" + key + "' must be a finite number");
    return v;
  } catch (const YAML::Exception&) {
    yamlError(path, "'" + key + "' is not a number");
  }
}

// 1..3 numbers from a YAML sequence (origin, start).
std::vector<double> yamlNumbers(const YAML::Node& node, const std::string& key, const std::string& path,
                                std::size_t min_count, std::size_t max_count) {
  if (!node.IsSequence() || node.size() < min_count || node.size() > max_count) {
    yamlError(path, "'" + key + "' must be a list of " + std::to_string(min_count) +
                        (min_count == max_count ? "" : " to " + std::to_string(max_count)) + " numbers");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i) out.push_back(yamlNumber(node[i], key, path));
  return out;
}

// Width and height from the header of a PNG, PNM or BMP file (the formats maps come in), or
// false for another format or a header too short to tell: then OpenCV decodes and decides.
// The first `count` numeric fields of a PNM header in h[0, n) ("P5 <w> <h> <maxval>",
// whitespace and '#' comments between them); `end` (optional) receives the index after the last.
// False when one is missing or longer than 12 digits (beyond any size: OpenCV refuses it).
bool pnmFields(const char* h, std::size_t n, std::uint64_t* v, int count, std::size_t* end) {
  std::size_t k = 2;
  for (int i = 0; i < count; ++i) {
    while (k < n && (std::isspace(static_cast<unsigned char>(h[k])) || h[k] == '#')) {
      if (h[k] == '#') {
        while (k < n && h[k] != '\n') ++k;
      } else {
        ++k;
      }
    }
    if (k >= n || !std::isdigit(static_cast<unsigned char>(h[k]))) return false;
    v[i] = 0;
    for (int digits = 0; k < n && std::isdigit(static_cast<unsigned char>(h[k])); ++k) {
      if (++digits > 12) return false;
      v[i] = v[i] * 10 + static_cast<std::uint64_t>(h[k] - '0');
    }
  }
  if (end != nullptr) *end = k;
  return true;
}

bool peekImageSize(const std::string& path, std::uint64_t* width, std::uint64_t* height) {
  std::ifstream in(path, std::ios::binary);
  char h[512] = {};
  in.read(h, sizeof h);
  const auto n = static_cast<std::size_t>(in.gcount());
  const auto u8 = [&](std::size_t k) { return static_cast<std::uint64_t>(static_cast<unsigned char>(h[k])); };
  if (n >= 24 && std::memcmp(h, "\x89PNG\r\n\x1a\n", 8) == 0 && std::memcmp(h + 12, "IHDR", 4) == 0) {
    *width = u8(16) << 24 | u8(17) << 16 | u8(18) << 8 | u8(19);
    *height = u8(20) << 24 | u8(21) << 16 | u8(22) << 8 | u8(23);
    return true;
  }
  if (n >= 26 && h[0] == 'B' && h[1] == 'M') {
    const std::uint64_t dib = u8(14) | u8(15) << 8 | u8(16) << 16 | u8(17) << 24;
    if (dib == 12) {  // BITMAPCOREHEADER: 16-bit sizes
      *width = u8(18) | u8(19) << 8;
      *height = u8(20) | u8(21) << 8;
      return true;
    }
    const auto i32 = [&](std::size_t k) {
      return static_cast<std::int32_t>(static_cast<std::uint32_t>(u8(k) | u8(k + 1) << 8 | u8(k + 2) << 16 | u8(k + 3) << 24));
    };
    // Negative heights mean top-down rows.
    *width = static_cast<std::uint64_t>(std::abs(static_cast<std::int64_t>(i32(18))));
    *height = static_cast<std::uint64_t>(std::abs(static_cast<std::int64_t>(i32(22))));
    return true;
  }
  if (n >= 2 && h[0] == 'P' && h[1] >= '1' && h[1] <= '6') {
    std::uint64_t v[2] = {0, 0};
    if (!pnmFields(h, n, v, 2, nullptr)) return false;
    *width = v[0];
    *height = v[1];
    return true;
  }
  return false;
}

// Why the file at `path` is cut short, for the formats whose end can be checked without decoding
// ("" when it is whole or its format is not one of them). Checked before OpenCV decodes: its
// decoders print their own line (libpng's "Read Error") and some return a partial image.
std::string truncation(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = in.tellg();
  if (!in || size < 8) return "";
  std::string head(static_cast<std::size_t>(std::min<std::streamoff>(size, 512)), '\0');
  std::string tail(static_cast<std::size_t>(std::min<std::streamoff>(size, 12)), '\0');
  in.seekg(0);
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  in.seekg(size - static_cast<std::streamoff>(tail.size()));
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  if (!in) return "";
  if (head.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    return tail.size() == 12 && tail.compare(4, 4, "IEND") == 0 ? "" : "it is truncated (no PNG end chunk)";
  }
  if (static_cast<unsigned char>(head[0]) == 0xFF && static_cast<unsigned char>(head[1]) == 0xD8) {
    const auto b = [&](std::size_t k) { return static_cast<unsigned char>(tail[tail.size() - k]); };
    return b(2) == 0xFF && b(1) == 0xD9 ? "" : "it is truncated (no JPEG end marker)";
  }
  if (head[0] == 'P' && (head[1] == '5' || head[1] == '6')) {
    // "P5 <w> <h> <maxval>" and one whitespace byte, then the pixels.
    std::uint64_t v[3] = {0, 0, 0};
    std::size_t k = 0;
    if (!pnmFields(head.data(), head.size(), v, 3, &k)) return "";
    if (v[0] > kMaxMapImagePixels || v[1] > kMaxMapImagePixels) return "";  // the size check reports it
    const std::uint64_t bytes = v[0] * v[1] * (head[1] == '6' ? 3u : 1u) * (v[2] > 255 ? 2u : 1u);
    if (static_cast<std::uint64_t>(size) < k + 1 + bytes) {
      return "it is truncated (" + std::to_string(static_cast<std::uint64_t>(size) - std::min<std::uint64_t>(k + 1, size)) +
             " of " + std::to_string(bytes) + " pixel bytes)";
    }
  }
  return "";
}

void requirePixelsWithinLimit(const std::string& name, std::uint64_t width, std::uint64_t height) {
  // Each factor is checked first, so the product (< 1e16) cannot overflow.
  if (width > kMaxMapImagePixels || height > kMaxMapImagePixels || width * height > kMaxMapImagePixels) {
    throw std::runtime_error("map image '" + name + "' is " + std::to_string(width) + " x " + std::to_string(height) +
                             " px, more than the limit of " + std::to_string(kMaxMapImagePixels) +
                             " (kMaxMapImagePixels)");
  }
}

}  // namespace

void MapImageOptions::validate() const {
  requirePositive("MapImageOptions::resolution_m", resolution_m);
  requireField(std::isfinite(origin.x_m) && std::fabs(origin.x_m) <= kMaxMapOriginM, "MapImageOptions::origin.x_m",
               "finite and within 1e9 m of 0 (kMaxMapOriginM)", origin.x_m);
  requireField(std::isfinite(origin.y_m) && std::fabs(origin.y_m) <= kMaxMapOriginM, "MapImageOptions::origin.y_m",
               "finite and within 1e9 m of 0 (kMaxMapOriginM)", origin.y_m);
  requireField(std::isfinite(origin.theta_rad), "MapImageOptions::origin.theta_rad", "finite", origin.theta_rad);
  requireField(occupied_thresh >= 0.0 && occupied_thresh <= 1.0, "MapImageOptions::occupied_thresh", "in [0, 1]",
               occupied_thresh);
  requireField(free_thresh >= 0.0 && free_thresh <= occupied_thresh, "MapImageOptions::free_thresh",
               "in [0, occupied_thresh]", free_thresh);
  requireField(start_marker_tolerance >= 0 && start_marker_tolerance <= 255, "MapImageOptions::start_marker_tolerance",
               "in [0, 255]", start_marker_tolerance);
  requireField(!start || (std::isfinite(start->x_m) && std::isfinite(start->y_m) && std::isfinite(start->theta_rad)),
               "MapImageOptions::start", "finite", start ? start->x_m : 0.0);
}

Point2 LoadedMap::mapToGrid(const Point2& p_map) const {
  if (origin_yaw_rad == 0.0) return p_map;
  const double c = std::cos(origin_yaw_rad), s = std::sin(origin_yaw_rad);
  const double dx = p_map.x_m - geometry.origin_x_m, dy = p_map.y_m - geometry.origin_y_m;
  return {geometry.origin_x_m + c * dx + s * dy, geometry.origin_y_m - s * dx + c * dy};
}

Point2 LoadedMap::gridToMap(const Point2& p_grid) const {
  if (origin_yaw_rad == 0.0) return p_grid;
  const double c = std::cos(origin_yaw_rad), s = std::sin(origin_yaw_rad);
  const double dx = p_grid.x_m - geometry.origin_x_m, dy = p_grid.y_m - geometry.origin_y_m;
  return {geometry.origin_x_m + c * dx - s * dy, geometry.origin_y_m + s * dx + c * dy};
}

LoadedMap mapFromImage(const cv::Mat& image_in, const MapImageOptions& options, const std::string& name) {
  options.validate();
  if (image_in.empty() || image_in.cols <= 0 || image_in.rows <= 0) {
    throw std::runtime_error("map image '" + name + "' is empty");
  }
  requirePixelsWithinLimit(name, static_cast<std::uint64_t>(image_in.cols), static_cast<std::uint64_t>(image_in.rows));
  cv::Mat image;
  if (image_in.depth() == CV_8U) {
    image = image_in;
  } else if (image_in.depth() == CV_16U) {
    // map_server (SDL_image / libpng strip_16) keeps the high byte: truncate, do not round.
    image.create(image_in.rows, image_in.cols, CV_MAKETYPE(CV_8U, image_in.channels()));
    const int row_values = image_in.cols * image_in.channels();
    for (int r = 0; r < image_in.rows; ++r) {
      const auto* in = image_in.ptr<std::uint16_t>(r);
      auto* out = image.ptr<std::uint8_t>(r);
      for (int k = 0; k < row_values; ++k) out[k] = static_cast<std::uint8_t>(in[k] >> 8);
    }
  } else {
    throw std::runtime_error("map image '" + name + "' has an unsupported pixel depth (need 8 or 16 bits)");
  }
  const int n_channels = image.channels();
  if (n_channels < 1 || n_channels > 4) {
    throw std::runtime_error("map image '" + name + "' has " + std::to_string(n_channels) + " channels (need 1-4)");
  }
  const bool has_alpha = n_channels == 2 || n_channels == 4;
  // map_server: trinary averages every channel (alpha included); scale leaves alpha out.
  const int avg_channels = (options.mode == MapMode::kTrinary || !has_alpha) ? n_channels : n_channels - 1;
  // map_server's "alpha" is the last channel of the pixel in its R,G,B(,A) order: for 3-channel
  // images that is blue, which OpenCV stores first.
  const int alpha_channel = n_channels == 1 ? -1 : (n_channels == 3 ? 0 : n_channels - 1);

  LoadedMap map;
  map.geometry.origin_x_m = options.origin.x_m;
  map.geometry.origin_y_m = options.origin.y_m;
  map.geometry.resolution_m = options.resolution_m;
  map.geometry.size_x = image.cols;
  map.geometry.size_y = image.rows;
  map.origin_yaw_rad = options.origin.theta_rad;
  map.image_path = name;
  map.data.assign(static_cast<std::size_t>(image.cols) * static_cast<std::size_t>(image.rows), kOccupancyUnknown);

  const bool detect_marker = options.detect_start_marker && n_channels >= 3;
  const int tol = options.start_marker_tolerance;
  const auto& mk = options.start_marker_rgb;  // R, G, B
  double marker_sum_x = 0.0, marker_sum_y = 0.0;
  std::vector<std::size_t> marker_indices;

  for (int row = 0; row < image.rows; ++row) {
    const std::uint8_t* p = image.ptr<std::uint8_t>(row);
    const int iy = image.rows - 1 - row;
    for (int ix = 0; ix < image.cols; ++ix, p += n_channels) {
      const std::size_t idx = map.geometry.index(ix, iy);
      if (detect_marker && std::abs(p[2] - mk[0]) <= tol && std::abs(p[1] - mk[1]) <= tol &&
          std::abs(p[0] - mk[2]) <= tol) {
        map.data[idx] = kOccupancyFree;
        marker_indices.push_back(idx);
        marker_sum_x += ix + 0.5;
        marker_sum_y += iy + 0.5;
        continue;
      }
      int color_sum = 0;
      for (int k = 0; k < avg_channels; ++k) color_sum += p[k];
      double color_avg = color_sum / static_cast<double>(avg_channels);
      const int alpha = alpha_channel < 0 ? 1 : p[alpha_channel];
      if (options.negate) color_avg = 255.0 - color_avg;
      const double occ = (255.0 - color_avg) / 255.0;
      std::int8_t value;
      if (occ > options.occupied_thresh) {
        value = kOccupancyOccupied;
      } else if (occ < options.free_thresh) {
        value = kOccupancyFree;
      } else if (options.mode == MapMode::kTrinary || alpha < 1) {
        value = kOccupancyUnknown;
      } else {
        // Here free_thresh <= occ <= occupied_thresh; equal thresholds leave only occ == both (ratio 1).
        const double span = options.occupied_thresh - options.free_thresh;
        const double ratio = span > 0.0 ? (occ - options.free_thresh) / span : 1.0;
        value = static_cast<std::int8_t>(1.0 + 98.0 * std::clamp(ratio, 0.0, 1.0));
      }
      map.data[idx] = value;
    }
  }

  map.marker_cells = marker_indices.size();
  if (options.start) {
    map.start = options.start;
    map.start_source = "options";
  } else if (!marker_indices.empty()) {
    // Centroid of the marker; if that is not itself a marker cell (odd shapes, several patches),
    // the marker cell nearest to it.
    const double cx = marker_sum_x / static_cast<double>(marker_indices.size());
    const double cy = marker_sum_y / static_cast<double>(marker_indices.size());
    double best = std::numeric_limits<double>::infinity();
    Point2 best_cell;
    for (std::size_t idx : marker_indices) {
      const int ix = static_cast<int>(idx % static_cast<std::size_t>(image.cols));
      const int iy = static_cast<int>(idx / static_cast<std::size_t>(image.cols));
      const double d2 = (ix + 0.5 - cx) * (ix + 0.5 - cx) + (iy + 0.5 - cy) * (iy + 0.5 - cy);
      if (d2 < best) {
        best = d2;
        best_cell = {ix + 0.5, iy + 0.5};
      }
    }
    Point2 p{cx, cy};
    const std::size_t centroid_idx = map.geometry.index(static_cast<int>(std::floor(cx)), static_cast<int>(std::floor(cy)));
    if (std::find(marker_indices.begin(), marker_indices.end(), centroid_idx) == marker_indices.end()) p = best_cell;
    const Point2 grid{options.origin.x_m + p.x_m * options.resolution_m,
                      options.origin.y_m + p.y_m * options.resolution_m};
    const Point2 m = map.gridToMap(grid);
    map.start = Pose2{m.x_m, m.y_m, 0.0};
    map.start_source = "marker";
  }
  return map;
}

LoadedMap loadMapImage(const std::string& image_path, const MapImageOptions& options) {
  options.validate();
  std::error_code ec;
  if (!fs::exists(image_path, ec)) throw std::runtime_error("map image '" + image_path + "' does not exist");
  if (!fs::is_regular_file(image_path, ec)) throw std::runtime_error("map image '" + image_path + "' is not a file");
  if (fs::file_size(image_path, ec) == 0) throw std::runtime_error("map image '" + image_path + "' is empty");
  std::uint64_t width = 0, height = 0;
  if (peekImageSize(image_path, &width, &height)) requirePixelsWithinLimit(image_path, width, height);
  const std::string cut = truncation(image_path);
  if (!cut.empty()) throw std::runtime_error("map image '" + image_path + "' cannot be read: " + cut);
  cv::Mat image;
  try {
    image = cv::imread(image_path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty()) {
    throw std::runtime_error("map image '" + image_path + "' is not an image OpenCV can read");
  }
  return mapFromImage(image, options, image_path);
}

MapYaml parseMapYaml(const std::string& yaml_path) {
  std::error_code ec;
  if (!fs::exists(yaml_path, ec)) yamlError(yaml_path, "file does not exist");
  if (!fs::is_regular_file(yaml_path, ec)) yamlError(yaml_path, "not a file");
  std::ifstream in(yaml_path, std::ios::binary);
  if (!in) yamlError(yaml_path, "cannot open");
  return parseMapYaml(in, yaml_path);
}

MapYaml parseMapYaml(std::istream& in, const std::string& yaml_path) {
  YAML::Node doc;
  try {
    doc = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    // yaml-cpp quotes the offending character, which may be a newline or a NUL.
    yamlError(yaml_path, "parse error: " + excerpt(e.what(), 200));
  }
  if (!doc.IsMap()) yamlError(yaml_path, "not a YAML mapping (empty or not a map_server file)");

  MapYaml out;
  MapImageOptions& o = out.options;
  if (!doc["image"]) yamlError(yaml_path, "missing 'image'");
  std::string image;
  try {
    image = doc["image"].as<std::string>();
  } catch (const YAML::Exception&) {
    yamlError(yaml_path, "'image' is not a string");
  }
  if (image.empty()) yamlError(yaml_path, "'image' is empty");
  const fs::path image_p(image);
  out.image_path = image_p.is_absolute() ? image : (fs::path(yaml_path).parent_path() / image_p).string();

  if (!doc["resolution"]) yamlError(yaml_path, "missing 'resolution'");
  o.resolution_m = yamlNumber(doc["resolution"], "resolution", yaml_path);
  if (!(o.resolution_m > 0.0)) yamlError(yaml_path, "'resolution' must be > 0 (got " + num(o.resolution_m) + ")");

  const auto missing = [&](const std::string& key, const std::string& def) {
    out.warnings.push_back("map YAML '" + yaml_path + "': no '" + key + "' (map_server requires it), using " + def);
  };
  if (doc["origin"]) {
    const auto v = yamlNumbers(doc["origin"], "origin", yaml_path, 3, 3);
    o.origin = Pose2{v[0], v[1], v[2]};
  } else {
    missing("origin", "[0, 0, 0]");
  }
  if (doc["negate"]) {
    const YAML::Node n = doc["negate"];
    try {
      o.negate = n.as<int>() != 0;
    } catch (const YAML::Exception&) {
      try {
        o.negate = n.as<bool>();
      } catch (const YAML::Exception&) {
        yamlError(yaml_path, "'negate' must be 0, 1, true or false");
      }
    }
  } else {
    missing("negate", "0");
  }
  if (doc["occupied_thresh"]) {
    o.occupied_thresh = yamlNumber(doc["occupied_thresh"], "occupied_thresh", yaml_path);
  } else {
    missing("occupied_thresh", num(o.occupied_thresh));
  }
  if (doc["free_thresh"]) {
    o.free_thresh = yamlNumber(doc["free_thresh"], "free_thresh", yaml_path);
  } else {
    missing("free_thresh", num(o.free_thresh));
  }
  if (doc["mode"]) {
    std::string mode;
    try {
      mode = doc["mode"].as<std::string>();
    } catch (const YAML::Exception&) {
      yamlError(yaml_path, "'mode' is not a string");
    }
    if (mode == "trinary") {
      o.mode = MapMode::kTrinary;
    } else if (mode == "scale") {
      o.mode = MapMode::kScale;
    } else if (mode == "raw") {
      yamlError(yaml_path, "mode 'raw' gives no occupancy ground truth (use trinary or scale)");
    } else {
      yamlError(yaml_path, "invalid mode '" + excerpt(mode) + "' (trinary, scale)");
    }
  }
  if (doc["start"]) {
    const auto v = yamlNumbers(doc["start"], "start", yaml_path, 2, 3);
    o.start = Pose2{v[0], v[1], v.size() > 2 ? v[2] : 0.0};
  }
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    yamlError(yaml_path, e.what());
  }
  return out;
}

LoadedMap loadMapYaml(const std::string& yaml_path) {
  MapYaml y = parseMapYaml(yaml_path);
  LoadedMap map = loadMapImage(y.image_path, y.options);
  map.yaml_path = yaml_path;
  if (map.start_source == "options") map.start_source = "yaml";
  map.warnings.insert(map.warnings.begin(), y.warnings.begin(), y.warnings.end());
  return map;
}

LoadedMap loadMap(const std::string& path, const MapImageOptions& options) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".yaml" || ext == ".yml") return loadMapYaml(path);
  return loadMapImage(path, options);
}

void saveMapYaml(const LoadedMap& map, const std::string& yaml_path, const std::string& image_file) {
  map.geometry.validate();
  if (map.data.size() != static_cast<std::size_t>(map.geometry.size_x) * static_cast<std::size_t>(map.geometry.size_y) ||
      map.data.empty()) {
    throw std::invalid_argument("saveMapYaml: map data size does not match its geometry");
  }
  cv::Mat img(map.geometry.size_y, map.geometry.size_x, CV_8UC1);
  for (int iy = 0; iy < map.geometry.size_y; ++iy) {
    std::uint8_t* row = img.ptr<std::uint8_t>(map.geometry.size_y - 1 - iy);
    for (int ix = 0; ix < map.geometry.size_x; ++ix) {
      const std::int8_t v = map.at(ix, iy);
      row[ix] = v == kOccupancyFree ? 254 : (v == kOccupancyOccupied ? 0 : 205);
    }
  }
  const fs::path image_path = fs::path(yaml_path).parent_path() / image_file;
  std::string ext = fs::path(image_file).extension().string();
  if (ext.empty()) throw std::invalid_argument("saveMapYaml: image file '" + image_file + "' has no extension");
  writeFileAtomic(image_path.string(), encodeImage(ext, img));

  std::ostringstream y;
  y << std::setprecision(10);
  y << "image: " << image_file << "\n"
    << "resolution: " << map.geometry.resolution_m << "\n"
    << "origin: [" << map.geometry.origin_x_m << ", " << map.geometry.origin_y_m << ", " << map.origin_yaw_rad << "]\n"
    << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  if (map.start) y << "start: [" << map.start->x_m << ", " << map.start->y_m << ", " << map.start->theta_rad << "]\n";
  writeFileAtomic(yaml_path, y.str());
}

}  // namespace hilbert_explorer
