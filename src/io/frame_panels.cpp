#include "covsim/io/frame_panels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <utility>
#include <vector>

#include "covsim/io/heatmap.hpp"

namespace covsim {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kPanel(38, 38, 38);
const cv::Scalar kText(235, 235, 235);
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kWhite(255, 255, 255);

std::string image_problem(const BgrImage& img) {
  if (img.width <= 0 || img.height <= 0) return "empty";
  if (img.pixels.size() != img.value_count()) {
    return std::to_string(img.width) + " x " + std::to_string(img.height) + " needs " +
           std::to_string(img.value_count()) + " bytes, has " + std::to_string(img.pixels.size());
  }
  return {};
}

cv::Mat view(const BgrImage& img) {
  // OpenCV does not write through this header: the const_cast only meets its signature.
  return cv::Mat(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.pixels.data()));
}

void to_image(const cv::Mat& m, BgrImage& out) {
  out.width = m.cols;
  out.height = m.rows;
  out.pixels.assign(m.data, m.data + m.total() * m.elemSize());
}

cv::Scalar bgr(const Eigen::Vector3f& rgb) {
  auto c = [](float v) { return std::clamp(static_cast<double>(v), 0.0, 1.0) * 255.0; };
  return {c(rgb.z()), c(rgb.y()), c(rgb.x())};
}

// Text with a dark halo, readable on any ground.
void text(cv::Mat& m, const std::string& s, cv::Point at, double scale, const cv::Scalar& colour) {
  const int thick = std::max(1, static_cast<int>(std::lround(scale * 2)));
  cv::putText(m, s, at, kFont, scale, kBlack, thick + 2, cv::LINE_AA);
  cv::putText(m, s, at, kFont, scale, colour, thick, cv::LINE_AA);
}

// A font scale for text that should be about `px` pixels high.
double font_for(int px) { return std::max(0.3, px / 22.0); }

std::string format(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// The length (1, 2 or 5 times a power of ten metres) nearest below `target` metres.
double nice_length(double target) {
  const double p = std::pow(10.0, std::floor(std::log10(target)));
  for (double k : {5.0, 2.0, 1.0}) {
    if (k * p <= target) return k * p;
  }
  return p;
}

}  // namespace

MosaicLayout mosaic_layout(std::size_t tiles, int tile_width, int tile_height) {
  if (tiles == 0) throw std::invalid_argument("mosaic: no tiles");
  if (tile_width <= 0 || tile_height <= 0) {
    throw std::invalid_argument("mosaic: tile size " + std::to_string(tile_width) + " x " +
                                std::to_string(tile_height) + " is empty");
  }
  MosaicLayout l;
  l.tile_width = tile_width;
  l.tile_height = tile_height;
  l.border = std::max(2, std::min(tile_width, tile_height) / 80);
  l.caption = std::max(18, tile_height / 10);
  const int n = static_cast<int>(std::min<std::size_t>(tiles, 1 << 20));
  const double cw = tile_width + 2.0 * l.border, ch = tile_height + 2.0 * l.border;
  int best_cols = n;  // one row, where no grid stays within 3:1
  double best_score = 1e300;
  for (int cols = 1; cols <= n; ++cols) {
    const int rows = (n + cols - 1) / cols;
    if ((rows - 1) * cols >= n) continue;  // a whole row of legend
    const double aspect = cols * cw / (rows * ch);
    if (aspect > 3.0 || aspect < 1.0 / 3.0) continue;
    const int spare = rows * cols - n;
    const double score = spare * 10.0 + std::abs(std::log(aspect / (16.0 / 9.0)));
    if (score < best_score) {
      best_score = score;
      best_cols = cols;
    }
  }
  l.cols = best_cols;
  l.rows = (n + best_cols - 1) / best_cols;
  l.width = l.cols * static_cast<int>(cw);
  l.height = l.rows * static_cast<int>(ch) + l.caption;
  return l;
}

void labelled_mosaic(const std::vector<const BgrImage*>& tiles, const MosaicText& t,
                     BgrImage& out) {
  if (tiles.empty()) throw std::invalid_argument("mosaic: no tiles");
  if (t.labels.size() != tiles.size() || t.colours.size() != tiles.size()) {
    throw std::invalid_argument("mosaic: " + std::to_string(tiles.size()) + " tiles, " +
                                std::to_string(t.labels.size()) + " labels, " +
                                std::to_string(t.colours.size()) + " colours");
  }
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    if (tiles[i] == nullptr)
      throw std::invalid_argument("mosaic: tile " + std::to_string(i) + " is null");
    std::string problem = image_problem(*tiles[i]);
    if (problem.empty() &&
        (tiles[i]->width != tiles[0]->width || tiles[i]->height != tiles[0]->height)) {
      problem = std::to_string(tiles[i]->width) + " x " + std::to_string(tiles[i]->height) +
                ", not the first tile's " + std::to_string(tiles[0]->width) + " x " +
                std::to_string(tiles[0]->height);
    }
    if (!problem.empty())
      throw std::invalid_argument("mosaic: tile " + std::to_string(i) + ": " + problem);
  }
  const MosaicLayout l = mosaic_layout(tiles.size(), tiles[0]->width, tiles[0]->height);
  cv::Mat m(l.height, l.width, CV_8UC3, kPanel);
  const int cw = l.tile_width + 2 * l.border, ch = l.tile_height + 2 * l.border;
  const double label_scale = font_for(std::max(12, l.tile_height / 14));
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const int c = static_cast<int>(i) % l.cols, r = static_cast<int>(i) / l.cols;
    const cv::Rect cell(c * cw, r * ch, cw, ch);
    cv::rectangle(m, cell, bgr(t.colours[i]), cv::FILLED);
    view(*tiles[i]).copyTo(
        m(cv::Rect(cell.x + l.border, cell.y + l.border, l.tile_width, l.tile_height)));
    int base = 0;
    const cv::Size sz = cv::getTextSize(t.labels[i], kFont, label_scale, 1, &base);
    const cv::Rect tag(cell.x + l.border, cell.y + l.border, sz.width + 8, sz.height + base + 6);
    cv::rectangle(m, tag, bgr(t.colours[i]), cv::FILLED);
    cv::putText(m, t.labels[i], {tag.x + 4, tag.y + sz.height + 3}, kFont, label_scale, kWhite, 1,
                cv::LINE_AA);
  }
  // The legend fills the cells after the last tile.
  const int first_spare = static_cast<int>(tiles.size());
  if (first_spare < l.rows * l.cols && !t.legend.empty()) {
    const int c = first_spare % l.cols, r = first_spare / l.cols;
    const int x = c * cw + 2 * l.border, w = (l.cols - c) * cw - 4 * l.border;
    const double s = font_for(std::max(11, l.tile_height / 18));
    int y = r * ch + 2 * l.border;
    for (const std::string& line : t.legend) {
      int base = 0;
      const cv::Size sz = cv::getTextSize(line, kFont, s, 1, &base);
      y += sz.height + base + 4;
      if (y > (r + 1) * ch - l.border) break;
      cv::putText(m, line, {x, y}, kFont, std::min(s, s * w / std::max(1, sz.width)), kText, 1,
                  cv::LINE_AA);
    }
  }
  const int strip_y = l.height - l.caption;
  if (!t.caption.empty()) {
    const double s = font_for(l.caption - 6);
    cv::putText(m, t.caption, {l.border * 2, l.height - l.caption / 4 - 2}, kFont, s, kText, 1,
                cv::LINE_AA);
  }
  if (t.colour_bar_c_star > 0.0) {
    const double s = font_for(l.caption - 8);
    const std::string lo = "Q 0", hi = format("%g = C*", t.colour_bar_c_star);
    int base = 0;
    const int hi_w = cv::getTextSize(hi, kFont, s, 1, &base).width;
    const int lo_w = cv::getTextSize(lo, kFont, s, 1, &base).width;
    const int bar_w = std::min(200, l.width / 4), bar_h = std::max(6, l.caption / 2);
    const int x1 = l.width - 2 * l.border - hi_w - 6, x0 = x1 - bar_w;
    const int y0 = strip_y + (l.caption - bar_h) / 2;
    if (x0 - lo_w - 6 > l.width / 3) {
      cv::Mat level(1, bar_w, CV_8UC1);
      for (int c = 0; c < bar_w; ++c) {
        level.at<std::uint8_t>(c) =
            static_cast<std::uint8_t>(std::lround(255.0 * c / std::max(1, bar_w - 1)));
      }
      cv::Mat colours, tall;
      cv::applyColorMap(level, colours, cv::COLORMAP_JET);
      cv::resize(colours, tall, {bar_w, bar_h}, 0, 0, cv::INTER_NEAREST);
      tall.copyTo(m(cv::Rect(x0, y0, bar_w, bar_h)));
      const int ty = l.height - l.caption / 4 - 2;
      cv::putText(m, lo, {x0 - lo_w - 6, ty}, kFont, s, kText, 1, cv::LINE_AA);
      cv::putText(m, hi, {x1 + 6, ty}, kFont, s, kText, 1, cv::LINE_AA);
    }
  }
  to_image(m, out);
}

int overview_panel_width(int height) { return std::max(110, height / 6); }

void decorate_overview(const BgrImage& render, const OverviewText& t, BgrImage& out) {
  const std::string problem = image_problem(render);
  if (!problem.empty()) throw std::invalid_argument("overview: " + problem);
  if (!(t.metres_per_pixel > 0.0) || !std::isfinite(t.metres_per_pixel)) {
    throw std::invalid_argument("overview: metres per pixel must be positive");
  }
  if (!(t.c_star > 0.0) || !std::isfinite(t.c_star))
    throw std::invalid_argument("overview: C* must be positive");
  if (t.robot_labels.size() != t.robots.size()) {
    throw std::invalid_argument("overview: " + std::to_string(t.robot_labels.size()) +
                                " labels for " + std::to_string(t.robots.size()) + " robots");
  }
  const int w = render.width, h = render.height, pw = overview_panel_width(h);
  cv::Mat m(h, w + pw, CV_8UC3, kPanel);
  view(render).copyTo(m(cv::Rect(0, 0, w, h)));
  cv::Mat image = m(cv::Rect(0, 0, w, h));
  const double s = font_for(std::clamp(std::min(w, h) / 45, 11, 24));

  // Robot ids beside the robots (above and to the right, clear of the body).
  const double id_scale = s * 0.8;
  for (std::size_t i = 0; i < t.robots.size(); ++i) {
    const cv::Point at(static_cast<int>(std::lround(t.robots[i].x())) + 6,
                       static_cast<int>(std::lround(t.robots[i].y())) - 6);
    text(image, t.robot_labels[i], at, id_scale, kWhite);
  }

  // Scale bar, bottom left: about a fifth of the width.
  const double metres = nice_length(0.2 * w * t.metres_per_pixel);
  const int bar = static_cast<int>(std::lround(metres / t.metres_per_pixel));
  const int by = h - 12, bx = 12;
  cv::rectangle(image, {bx - 1, by - 5}, {bx + bar + 1, by + 1}, kBlack, cv::FILLED);
  cv::rectangle(image, {bx, by - 4}, {bx + bar, by}, kWhite, cv::FILLED);
  text(image, format("%g m", metres), {bx, by - 10}, s * 0.85, kWhite);

  // Time and E, top left, last and on an opaque box: no footprint, id or other mark drawn over
  // the map shows through it.
  const std::string stamp = "t = " + format("%.1f", t.t) + " s   E = " + coverage_percent(t.E);
  int base = 0;
  const int thick = std::max(1, static_cast<int>(std::lround(s * 2)));
  const cv::Size sz = cv::getTextSize(stamp, kFont, s, thick + 2, &base);
  // The glyphs (no descenders) and their halo, and a margin: on a square D this stays in the
  // overview's margin outside D.
  const int pad = 4;
  const cv::Rect stamp_box(0, 0, std::min(w, sz.width + 3 * pad),
                           std::min(h, sz.height + thick + 2 * pad));
  cv::rectangle(image, stamp_box, kPanel, cv::FILLED);
  text(image, stamp, {pad + pad / 2, pad + sz.height}, s, kWhite);

  // Colour bar of Q on the panel: JET from 0 (bottom) to C* (top), as the heatmaps.
  const double ls = std::clamp(pw / 260.0, 0.35, 0.7);
  const int line = static_cast<int>(std::lround(30 * ls));
  const int top = 16 + 2 * line, bottom = h - 16 - 3 * line;
  const int bar_w = std::max(12, pw / 7), bar_x = 10;
  if (bottom - top > 20) {
    cv::Mat level(bottom - top, 1, CV_8UC1);
    for (int r = 0; r < level.rows; ++r) {
      level.at<std::uint8_t>(r) = static_cast<std::uint8_t>(
          std::lround(255.0 * (level.rows - 1 - r) / std::max(1, level.rows - 1)));
    }
    cv::Mat colours;
    cv::applyColorMap(level, colours, cv::COLORMAP_JET);
    cv::Mat wide;
    cv::resize(colours, wide, {bar_w, level.rows}, 0, 0, cv::INTER_NEAREST);
    wide.copyTo(m(cv::Rect(w + bar_x, top, bar_w, level.rows)));
    cv::rectangle(m, cv::Rect(w + bar_x, top, bar_w, level.rows), kText, 1);
    cv::putText(m, "Q", {w + bar_x, top - line}, kFont, ls * 1.3, kText, 1, cv::LINE_AA);
    // 0, the nice values between (colour_bar_ticks, as the heatmaps') and C*; a label that
    // would crowd its neighbours or C*'s is left out, its tick kept.
    const int th = cv::getTextSize("0", kFont, ls, 1, &base).height;
    const auto y_of = [&](double v) {
      return bottom - 1 - static_cast<int>(std::lround((bottom - 1 - top) * v / t.c_star));
    };
    const auto tick = [&](int y, const std::string& label) {
      cv::line(m, {w + bar_x + bar_w, y}, {w + bar_x + bar_w + 4, y}, kText, 1);
      if (!label.empty()) {
        cv::putText(m, label, {w + bar_x + bar_w + 7, y + th / 2}, kFont, ls, kText, 1,
                    cv::LINE_AA);
      }
    };
    tick(y_of(0.0), "0");
    int last = y_of(0.0);
    const int top_y = y_of(t.c_star);
    for (double v : colour_bar_ticks(t.c_star)) {
      const int y = y_of(v);
      const bool clear = last - y > th + 3 && y - top_y > th + 3;
      tick(y, clear ? colour_bar_label(v) : std::string());
      if (clear) last = y;
    }
    tick(top_y, format("C*=%g", t.c_star));
    // The key: the ground outside D as a swatch; a footprint as it is drawn, a sector's white
    // outline of the render's line width (thinned to stay an outline at the key's size).
    const int box = std::max(8, line * 2 / 3);
    const int reach = 2 * box;
    const int key_x = w + bar_x, text_x = key_x + reach + 6;
    int ky = bottom + line + 4;
    cv::rectangle(m, cv::Rect(key_x, ky - box, box, box), cv::Scalar(56, 56, 56), cv::FILLED);
    cv::rectangle(m, cv::Rect(key_x, ky - box, box, box), kText, 1);
    cv::putText(m, "outside D", {text_x, ky}, kFont, ls, kText, 1, cv::LINE_AA);
    ky += line + box / 3;
    const int lw = std::clamp(t.footprint_line_width, 1, std::max(1, box / 4));
    const cv::Point apex(key_x + lw / 2, ky - box / 2);
    std::vector<cv::Point> sector = {apex};
    constexpr int kArc = 8;
    constexpr double kHalfAngle = 0.36;
    for (int k = 0; k <= kArc; ++k) {
      const double a = -kHalfAngle + 2.0 * kHalfAngle * k / kArc;
      const double r = reach - 1 - lw / 2.0;
      sector.emplace_back(apex.x + static_cast<int>(std::lround(r * std::cos(a))),
                          apex.y + static_cast<int>(std::lround(r * std::sin(a))));
    }
    cv::polylines(m, sector, true, kWhite, lw, cv::LINE_AA);
    cv::putText(m, "footprint", {text_x, ky}, kFont, ls, kText, 1, cv::LINE_AA);
  }
  to_image(m, out);
}

std::string coverage_percent(double E) {
  const double pct = 100.0 * E;
  if (!(pct > 0.0)) return "0 %";
  return format(pct >= 0.1 ? "%.1f" : "%.2g", pct) + " %";
}

}  // namespace covsim
