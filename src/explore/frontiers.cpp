#include "hilbert_explorer/explore/frontiers.h"

#include <cmath>
#include <deque>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "hilbert_explorer/config_check.h"

namespace hilbert_explorer {
namespace {

// The uncertain cells next to unknown space (4-neighbours) within `depth` 8-steps of a cluster's
// cells, by a breadth-first walk through such cells: the wall band at the cluster's ends; 0 unless
// they form two groups at least (the two sides of an opening).
std::size_t bandCellsAtEnds(const cv::Mat& cls, const cv::Mat& labels, int label, const cv::Rect& box, int depth) {
  const auto kUnknown = static_cast<std::uint8_t>(CellClass::kUnknown);
  const auto kUncertain = static_cast<std::uint8_t>(CellClass::kUncertain);
  const cv::Rect window = cv::Rect(box.x - depth, box.y - depth, box.width + 2 * depth, box.height + 2 * depth) &
                          cv::Rect(0, 0, cls.cols, cls.rows);
  const auto band = [&](int c, int r) {
    if (cls.at<std::uint8_t>(r, c) != kUncertain) return false;
    return (c > 0 && cls.at<std::uint8_t>(r, c - 1) == kUnknown) || (c + 1 < cls.cols && cls.at<std::uint8_t>(r, c + 1) == kUnknown) ||
           (r > 0 && cls.at<std::uint8_t>(r - 1, c) == kUnknown) || (r + 1 < cls.rows && cls.at<std::uint8_t>(r + 1, c) == kUnknown);
  };
  cv::Mat seen = cv::Mat::zeros(window.size(), CV_8U);
  std::deque<std::pair<cv::Point, int>> queue;
  for (int r = box.y; r < box.y + box.height; ++r) {
    for (int c = box.x; c < box.x + box.width; ++c) {
      if (labels.at<int>(r, c) != label) continue;
      seen.at<std::uint8_t>(r - window.y, c - window.x) = 1;
      queue.push_back({{c, r}, 0});
    }
  }
  std::size_t found = 0;
  std::vector<cv::Point> band_cells;
  while (!queue.empty()) {
    const auto [p, d] = queue.front();
    queue.pop_front();
    if (d == depth) continue;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const cv::Point q{p.x + dx, p.y + dy};
        if (!window.contains(q)) continue;
        std::uint8_t& s = seen.at<std::uint8_t>(q.y - window.y, q.x - window.x);
        if (s || !band(q.x, q.y)) continue;
        s = 2;
        ++found;
        band_cells.push_back(q);
        queue.push_back({q, d + 1});
      }
    }
  }
  // Only an opening's frontier meets the band at two ends (two jambs, or a jamb and a wall): band
  // cells in one group are a wall beside a speck, which the band is there to silence.
  int groups = 0;
  for (const cv::Point& start : band_cells) {
    std::uint8_t& s0 = seen.at<std::uint8_t>(start.y - window.y, start.x - window.x);
    if (s0 != 2) continue;
    ++groups;
    s0 = 3;
    std::vector<cv::Point> stack{start};
    while (!stack.empty()) {
      const cv::Point p = stack.back();
      stack.pop_back();
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const cv::Point q{p.x + dx, p.y + dy};
          if (!window.contains(q)) continue;
          std::uint8_t& s = seen.at<std::uint8_t>(q.y - window.y, q.x - window.x);
          if (s != 2) continue;
          s = 3;
          stack.push_back(q);
        }
      }
    }
  }
  return groups >= 2 ? found : 0;
}

}  // namespace

void FrontierConfig::validate() const { requireNonNegative("FrontierConfig::min_size_m", min_size_m); }

FrontierSet detectFrontiers(const MapView& view, const FrontierConfig& config) {
  config.validate();
  const GridGeometry& g = view.geometry();
  const cv::Mat& cls = view.frontierClasses();  // frontiers need beams (map_view.h)
  const auto kFree = static_cast<std::uint8_t>(CellClass::kFree);
  const auto kUnknown = static_cast<std::uint8_t>(CellClass::kUnknown);
  cv::Mat mask = cv::Mat::zeros(g.size_y, g.size_x, CV_8U);
  for (int r = 0; r < g.size_y; ++r) {
    const std::uint8_t* row = cls.ptr<std::uint8_t>(r);
    const std::uint8_t* up = r + 1 < g.size_y ? cls.ptr<std::uint8_t>(r + 1) : nullptr;
    const std::uint8_t* down = r > 0 ? cls.ptr<std::uint8_t>(r - 1) : nullptr;
    std::uint8_t* out = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < g.size_x; ++c) {
      if (row[c] != kFree) continue;
      const bool unknown_next = (c > 0 && row[c - 1] == kUnknown) || (c + 1 < g.size_x && row[c + 1] == kUnknown) ||
                                (up && up[c] == kUnknown) || (down && down[c] == kUnknown);
      if (unknown_next) out[c] = 255;
    }
  }
  FrontierSet set;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<int> id_of_label(static_cast<std::size_t>(n), -1);
  for (int l = 1; l < n; ++l) {
    const double size_m = stats.at<int>(l, cv::CC_STAT_AREA) * g.resolution_m;
    if (size_m < config.min_size_m) {
      const int depth = static_cast<int>(std::ceil(view.config().wall_band_m / g.resolution_m - 1e-9));
      if (!config.count_wall_band || depth <= 0) continue;
      const cv::Rect box(stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP), stats.at<int>(l, cv::CC_STAT_WIDTH),
                         stats.at<int>(l, cv::CC_STAT_HEIGHT));
      const double with_band_m = size_m + bandCellsAtEnds(cls, labels, l, box, depth) * g.resolution_m;
      if (with_band_m < config.min_size_m) continue;
    }
    Frontier f;
    f.id = static_cast<int>(set.frontiers.size());
    f.size_m = size_m;
    // centroids are in (col, row) pixel coordinates: cell centres are at + 0.5.
    f.centroid = {g.origin_x_m + (centroids.at<double>(l, 0) + 0.5) * g.resolution_m,
                  g.origin_y_m + (centroids.at<double>(l, 1) + 0.5) * g.resolution_m};
    id_of_label[static_cast<std::size_t>(l)] = f.id;
    set.frontiers.push_back(std::move(f));
  }
  set.labels = cv::Mat(g.size_y, g.size_x, CV_32S, cv::Scalar(-1));
  for (int r = 0; r < g.size_y; ++r) {
    const int* lab = labels.ptr<int>(r);
    int* out = set.labels.ptr<int>(r);
    for (int c = 0; c < g.size_x; ++c) {
      if (lab[c] <= 0) continue;
      const int id = id_of_label[static_cast<std::size_t>(lab[c])];
      if (id < 0) continue;
      out[c] = id;
      set.frontiers[static_cast<std::size_t>(id)].cells.push_back(static_cast<std::int32_t>(g.index(c, r)));
    }
  }
  return set;
}

}  // namespace hilbert_explorer
