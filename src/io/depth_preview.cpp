#include "covsim/io/depth_preview.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace covsim {
namespace {

using Lut = std::array<cv::Vec3b, 256>;

// VIRIDIS, index 0 (dark purple) to 255 (yellow).
const Lut& viridis() {
  static const Lut lut = [] {
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
    cv::Mat bgr;
    cv::applyColorMap(ramp, bgr, cv::COLORMAP_VIRIDIS);
    Lut l;
    for (int i = 0; i < 256; ++i) l[static_cast<std::size_t>(i)] = bgr.at<cv::Vec3b>(0, i);
    return l;
  }();
  return lut;
}

// The colour of depth d (m): near yellow, far purple, nothing seen black.
cv::Vec3b colour_of(float d, double max_m) {
  if (!(d > 0.0f)) return cv::Vec3b(0, 0, 0);  // 0, negative or NaN: no return
  const double f = std::min(1.0, static_cast<double>(d) / max_m);
  return viridis()[static_cast<std::size_t>(std::lround(255.0 * (1.0 - f)))];
}

// A tick step of 1, 2 or 5 times a power of ten giving at most 5 intervals over [0, max_m].
double tick_step(double max_m) {
  const double raw = max_m / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

}  // namespace

void depth_preview(const DepthImage& depth, double max_m, BgrImage& out) {
  if (depth.width <= 0 || depth.height <= 0) {
    throw std::invalid_argument("depth_preview: empty depth image (" + std::to_string(depth.width) +
                                " x " + std::to_string(depth.height) + ")");
  }
  if (depth.pixels.size() != depth.value_count()) {
    throw std::invalid_argument("depth_preview: " + std::to_string(depth.pixels.size()) +
                                " pixels for a " + std::to_string(depth.width) + " x " +
                                std::to_string(depth.height) + " depth image");
  }
  if (!(max_m > 0.0) || !std::isfinite(max_m)) {
    throw std::invalid_argument("depth_preview: max_m " + std::to_string(max_m) +
                                " is not a positive finite depth");
  }
  const int w = depth.width, h = depth.height;
  out.width = w;
  out.height = h + kDepthLegendHeight;
  out.pixels.assign(out.value_count(), 0);
  cv::Mat img(out.height, out.width, CV_8UC3, out.pixels.data());
  for (int y = 0; y < h; ++y) {
    const float* row = depth.pixels.data() + static_cast<std::size_t>(y) * w;
    cv::Vec3b* dst = img.ptr<cv::Vec3b>(y);
    for (int x = 0; x < w; ++x) dst[x] = colour_of(row[x], max_m);
  }

  // The legend: dark grey, a bar from 0 m at x0 to max_m at x1, ticks and labels below it.
  const cv::Scalar grey(48, 48, 48), white(235, 235, 235);
  img(cv::Rect(0, h, w, kDepthLegendHeight)).setTo(grey);
  const int margin = std::min(8, std::max(0, (w - 2) / 2));
  const int x0 = margin, x1 = std::max(margin + 1, w - 1 - margin);
  const int bar_top = h + 3, bar_bottom = h + 12;
  for (int x = x0; x <= x1 && x < w; ++x) {
    const double d = std::max(1e-9, max_m * (x - x0) / (x1 - x0));
    const cv::Vec3b c = colour_of(static_cast<float>(d), max_m);
    for (int y = bar_top; y < bar_bottom; ++y) img.at<cv::Vec3b>(y, x) = c;
  }
  const double step = tick_step(max_m);
  const int ticks = static_cast<int>(std::floor(max_m / step + 1e-9));
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const double scale = 0.35;
  for (int k = 0; k <= ticks; ++k) {
    const double v = k * step;
    const int x = x0 + static_cast<int>(std::lround((x1 - x0) * v / max_m));
    cv::line(img, {x, bar_bottom}, {x, bar_bottom + 3}, white, 1);
    char label[32];
    std::snprintf(label, sizeof label, k == ticks ? "%g m" : "%g", v);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(label, font, scale, 1, &baseline);
    const int left = std::clamp(x - size.width / 2, 0, std::max(0, w - size.width));
    cv::putText(img, label, {left, h + kDepthLegendHeight - 4}, font, scale, white, 1, cv::LINE_AA);
  }
}

}  // namespace covsim
