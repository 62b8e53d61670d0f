// coveragePlot: a curve is drawn in its planner's colour where its points are, none where not.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "hilbert_explorer/viz/coverage_plot.h"

namespace he = hilbert_explorer;

namespace {

// Pixels of exactly this BGR colour.
int count(const cv::Mat& img, const cv::Vec3b& bgr) {
  int n = 0;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) n += img.at<cv::Vec3b>(r, c) == bgr;
  }
  return n;
}

}  // namespace

TEST(CoveragePlot, DrawsEachCurveInItsOwnColour) {
  const cv::Vec3b first(40, 40, 220), second(200, 120, 0);  // the palette's first two colours
  const cv::Mat one = he::coveragePlot({{"a", {{0.0, 0.0}, {50.0, 0.9}, {100.0, 1.0}}}}, "one curve");
  ASSERT_EQ(one.type(), CV_8UC3);
  EXPECT_EQ(one.cols, 800);
  EXPECT_EQ(one.rows, 500);
  EXPECT_GT(count(one, first), 200);  // the curve and its legend swatch
  EXPECT_EQ(count(one, second), 0);
  const cv::Mat two = he::coveragePlot({{"a", {{0.0, 0.0}, {100.0, 1.0}}}, {"b", {{0.0, 0.0}, {100.0, 0.5}}}}, "two");
  EXPECT_GT(count(two, second), 200);
}

TEST(CoveragePlot, NoCurvesIsAnEmptyFrame) {
  const cv::Mat img = he::coveragePlot({}, "nothing");
  EXPECT_EQ(count(img, cv::Vec3b(40, 40, 220)), 0);
  EXPECT_GT(count(img, cv::Vec3b(255, 255, 255)), 800 * 500 / 2);
}
