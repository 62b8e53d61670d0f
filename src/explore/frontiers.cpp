#include "hilbert_explorer/explore/frontiers.h"

#include <opencv2/imgproc.hpp>

#include "hilbert_explorer/config_check.h"

namespace hilbert_explorer {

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
    if (size_m < config.min_size_m) continue;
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
