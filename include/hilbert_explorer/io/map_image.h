#pragma once
/// \file map_image.h
/// Pictures of map products (CV_32F matrices laid out like a GridSpec: row 0 = lowest y). Every
/// renderer flips rows so that +y points up in the image, and appends a legend bar on the right
/// with the colour scale and its end values.

#include <string>

#include <opencv2/core.hpp>

namespace hilbert_explorer {

/// Occupancy probability as grey with a legend: p = 0 white (free), 1 black (occupied), 0.5 mid
/// grey (unknown). Input CV_32F in [0, 1]; output CV_8UC3.
cv::Mat renderOccupancy(const cv::Mat& p_occupied, const std::string& title = "p(occupied)");

/// Any scalar field through the viridis colour map, clamped to [vmin, vmax] (vmin < vmax), with a
/// legend showing vmin and vmax. Input CV_32F; output CV_8UC3.
cv::Mat renderScalar(const cv::Mat& values, double vmin, double vmax, const std::string& title);

/// Predictive variance on a log10 scale (the explored part spans decades below the prior), between
/// the whole decades that bracket its finite values (at least 1e-6), titled "log10 variance".
cv::Mat renderVariance(const cv::Mat& variance);

/// Encodes an image in the format of `extension` (".png", ".jpg", ...) into bytes. Throws
/// std::runtime_error if OpenCV cannot.
std::string encodeImage(const std::string& extension, const cv::Mat& image);

/// Writes an image atomically (temporary file renamed into place); the format follows the
/// extension. Throws std::runtime_error naming the file on failure.
void writeImage(const std::string& path, const cv::Mat& image);

}  // namespace hilbert_explorer
