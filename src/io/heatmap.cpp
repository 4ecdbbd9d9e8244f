#include "covsim/io/heatmap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "covsim/core/sector.hpp"
#include "covsim/io/output_dir.hpp"

namespace covsim {
namespace {

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kBlack(0, 0, 0);
const cv::Vec3b kMaskGrey(128, 128, 128);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.45;
constexpr double kTitleScale = 0.6;
constexpr double kIdScale = 0.5;
constexpr int kShift = 4;  // drawing coordinates in 1/16 pixel
constexpr double kSub = 16.0;

void check_sizes(const Grid& g, const std::vector<float>& q, const std::vector<std::uint8_t>& mask,
                 double c_star) {
  if (g.nx <= 0 || g.ny <= 0) throw std::invalid_argument("heatmap: empty grid");
  const std::size_t cells = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny);
  if (q.size() != cells) {
    throw std::invalid_argument("heatmap: " + std::to_string(q.size()) + " values for a grid of " +
                                std::to_string(cells) + " cells");
  }
  if (!mask.empty() && mask.size() != cells) {
    throw std::invalid_argument("heatmap: mask of " + std::to_string(mask.size()) +
                                " cells for a grid of " + std::to_string(cells));
  }
  if (!(c_star > 0.0) || !std::isfinite(c_star)) {
    throw std::invalid_argument("heatmap: C* must be positive and finite");
  }
}

// Q / C* in 0..255, then JET; row 0 = the top cell row. Mask-0 cells grey.
cv::Mat colour_cells(const Grid& g, const std::vector<float>& q,
                     const std::vector<std::uint8_t>& mask, double c_star) {
  cv::Mat level(g.ny, g.nx, CV_8UC1);
  // Single precision and a plain rounding: this runs for every video frame.
  const auto scale = static_cast<float>(255.0 / c_star);
  for (int r = 0; r < g.ny; ++r) {
    const int iy = g.ny - 1 - r;
    auto* row = level.ptr<std::uint8_t>(r);
    const float* src = q.data() + g.index(0, iy);
    for (int ix = 0; ix < g.nx; ++ix) {
      float v = src[ix] * scale;
      if (!(v >= 0.0f)) v = 0.0f;  // also NaN
      if (v > 255.0f) v = 255.0f;
      row[ix] = static_cast<std::uint8_t>(v + 0.5f);
    }
  }
  cv::Mat bgr;
  cv::applyColorMap(level, bgr, cv::COLORMAP_JET);
  if (!mask.empty()) {
    for (int r = 0; r < g.ny; ++r) {
      const int iy = g.ny - 1 - r;
      auto* row = bgr.ptr<cv::Vec3b>(r);
      for (int ix = 0; ix < g.nx; ++ix) {
        if (mask[g.index(ix, iy)] == 0) row[ix] = kMaskGrey;
      }
    }
  }
  return bgr;
}

// The ticks of a vertical colour bar `rows` high from `top` (C*) down, top to bottom: put(v, y,
// labelled), unlabelled where a label would crowd the one above (C*'s ends at row `top_label`)
// or 0's (from row `bottom_label`).
template <class Put>
void label_ticks(const std::vector<double>& ticks, double c_star, int top, int rows, int text_h,
                 int top_label, int bottom_label, Put&& put) {
  int last = top_label;
  for (auto it = ticks.rbegin(); it != ticks.rend(); ++it) {
    const double v = *it;
    const int y = top + static_cast<int>(std::lround((rows - 1) * (1.0 - v / c_star)));
    const bool clear = y - text_h / 2 > last + 3 && y + text_h / 2 < bottom_label - 3;
    put(v, y, clear);
    if (clear) last = y + text_h / 2;
  }
}

std::string tick_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-9 ? 0.0 : v);
  return buf;
}

cv::Size text_size(const std::string& s, double scale) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, 1, &baseline);
}

void put_text(cv::Mat& img, const std::string& s, cv::Point at, double scale = kFontScale) {
  cv::putText(img, s, at, kFont, scale, kBlack, 1, cv::LINE_AA);
}

// World metres to sub-pixel drawing coordinates inside the map area (y up).
struct MapFrame {
  double xmin, ymax, ppm;
  cv::Point operator()(double x, double y) const {
    const double px = (x - xmin) * ppm - 0.5;
    const double py = (ymax - y) * ppm - 0.5;
    return {static_cast<int>(std::lround(px * kSub)), static_cast<int>(std::lround(py * kSub))};
  }
  int len(double metres) const { return static_cast<int>(std::lround(metres * ppm * kSub)); }
};

cv::Scalar bgr(const Eigen::Vector3f& rgb) {
  auto c = [](float v) { return std::clamp(static_cast<double>(v), 0.0, 1.0) * 255.0; };
  return {c(rgb.z()), c(rgb.y()), c(rgb.x())};
}

void check_overlay(const HeatmapOverlay& o) {
  const std::size_t n = o.robots.size();
  if ((!o.robot_labels.empty() && o.robot_labels.size() != n) ||
      (!o.robot_colours.empty() && o.robot_colours.size() != n)) {
    throw std::invalid_argument("heatmap: " + std::to_string(o.robot_labels.size()) +
                                " labels and " + std::to_string(o.robot_colours.size()) +
                                " colours for " + std::to_string(n) + " robots");
  }
}

void draw_overlay(cv::Mat& map, const MapFrame& f, const HeatmapOverlay& o) {
  const int lw = std::max(1, static_cast<int>(std::lround(f.ppm / 12.0)));
  if (o.draw_footprints) {
    constexpr int kArcSegments = 32;
    for (const Pose& p : o.robots) {
      if (o.sensing.shape == FootprintShape::disk) {
        cv::circle(map, f(p.x, p.y), f.len(disk_radius(o.sensing)), kWhite, lw, cv::LINE_AA,
                   kShift);
        continue;
      }
      std::vector<cv::Point> outline;
      for (const Eigen::Vector2d& v : sector_outline(o.sensing, p, kArcSegments))
        outline.push_back(f(v.x(), v.y()));
      cv::polylines(map, outline, true, kWhite, lw, cv::LINE_AA, kShift);
    }
  }
  const double wp_r = std::max(4.0 / f.ppm, 0.5);
  for (const Eigen::Vector2d& w : o.waypoints) {
    cv::circle(map, f(w.x(), w.y()), f.len(wp_r), kBlack, lw + 1, cv::LINE_AA, kShift);
  }
  // Obstacles as the overview shows them: discs of their colour seen from above, over the
  // footprints and waypoints on the ground.
  for (const Obstacle& ob : o.obstacles) {
    cv::circle(map, f(ob.centre.x(), ob.centre.y()), f.len(ob.radius), bgr(o.obstacle_colour),
               cv::FILLED, cv::LINE_AA, kShift);
  }
  const double body = std::max(3.0 / f.ppm, 0.4);  // metres on the image
  for (std::size_t i = 0; i < o.robots.size(); ++i) {
    const Pose& p = o.robots[i];
    const cv::Point c = f(p.x, p.y);
    const cv::Point tip =
        f(p.x + 3.5 * body * std::cos(p.theta), p.y + 3.5 * body * std::sin(p.theta));
    const cv::Scalar fill = o.robot_colours.empty() ? kBlack : bgr(o.robot_colours[i]);
    cv::line(map, c, tip, kWhite, lw + 1, cv::LINE_AA, kShift);
    cv::circle(map, c, f.len(body), fill, cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(map, c, f.len(body), kWhite, 1, cv::LINE_AA, kShift);
  }
  // The ids last, over the footprints and the other robots: each on a tag of its robot's
  // colour (white edge, white or black text, whichever reads) off a corner of the body, above
  // and right unless the heading line points there (then the corner opposite the heading).
  const double body_px = body * f.ppm;
  for (std::size_t i = 0; i < o.robot_labels.size(); ++i) {
    const Pose& p = o.robots[i];
    const Eigen::Vector3f rgb =
        o.robot_colours.empty() ? Eigen::Vector3f(0, 0, 0) : o.robot_colours[i];
    const bool light = 0.299f * rgb.x() + 0.587f * rgb.y() + 0.114f * rgb.z() > 0.6f;
    const double cx = (p.x - f.xmin) * f.ppm, cy = (f.ymax - p.y) * f.ppm;
    int base = 0;
    const cv::Size sz = cv::getTextSize(o.robot_labels[i], kFont, kIdScale, 1, &base);
    const int tw = sz.width + 6, th = sz.height + 6;
    const double hx = std::cos(p.theta), hy = -std::sin(p.theta);  // image rows run down
    bool right = true, up = true;
    if (hx > 0.0 && hy < 0.0) {  // the heading line crosses the upper right
      right = false;
      up = false;
    }
    // The other side where the map's edge would cut it.
    const int left_x = static_cast<int>(std::lround(cx - body_px - 1)) - tw;
    const int right_x = static_cast<int>(std::lround(cx + body_px + 1));
    const int up_y = static_cast<int>(std::lround(cy - body_px - 1)) - th;
    const int down_y = static_cast<int>(std::lround(cy + body_px + 1));
    if (right && right_x + tw > map.cols) right = false;
    if (!right && left_x < 0) right = true;
    if (up && up_y < 0) up = false;
    if (!up && down_y + th > map.rows) up = true;
    const int x = right ? right_x : left_x, y = up ? up_y : down_y;
    const cv::Rect tag(x, y, tw, th);
    cv::rectangle(map, tag, bgr(rgb), cv::FILLED);
    cv::rectangle(map, tag, kWhite, 1);
    cv::putText(map, o.robot_labels[i], {x + 3, y + 3 + sz.height}, kFont, kIdScale,
                light ? kBlack : kWhite, 1, cv::LINE_AA);
  }
}

}  // namespace

BgrImage heatmap_bgr(const Grid& g, const std::vector<float>& q,
                     const std::vector<std::uint8_t>& mask, double c_star) {
  check_sizes(g, q, mask, c_star);
  const cv::Mat bgr = colour_cells(g, q, mask, c_star);
  return {g.nx, g.ny, std::vector<std::uint8_t>(bgr.datastart, bgr.dataend)};
}

void write_heatmap_png(const std::filesystem::path& file, const Grid& g,
                       const std::vector<float>& q, const std::vector<std::uint8_t>& mask,
                       double c_star, const HeatmapOverlay& overlay, int pixels_per_metre,
                       const std::string& title) {
  check_sizes(g, q, mask, c_star);
  check_overlay(overlay);
  if (pixels_per_metre < 1) throw std::invalid_argument("heatmap: pixels_per_metre must be >= 1");
  const double ppm = pixels_per_metre;
  const double width_m = g.nx * g.h;
  const double height_m = g.ny * g.h;
  const double ymax = g.ymin + height_m;
  const int W = std::max(1, static_cast<int>(std::lround(width_m * ppm)));
  const int H = std::max(1, static_cast<int>(std::lround(height_m * ppm)));
  if (static_cast<double>(W) * H > 2.5e8) {
    throw std::invalid_argument("heatmap: " + std::to_string(W) + "x" + std::to_string(H) +
                                " pixels is too large; lower pixels_per_metre");
  }

  char cbuf[48];
  std::snprintf(cbuf, sizeof cbuf, "C*=%g", c_star);
  const std::string cstar_label = cbuf;
  const int left = 60;
  const int top = 50;
  const int bottom = 50;
  const int bar_gap = 18;
  const int bar_w = 18;
  const int right = bar_gap + bar_w + 10 + text_size(cstar_label, kFontScale).width + 10;
  const int title_w = text_size(title, kTitleScale).width + 20;
  const int canvas_w = std::max(left + W + right, title_w);
  cv::Mat canvas(top + H + bottom, canvas_w, CV_8UC3, kWhite);

  // The map itself.
  const cv::Mat cells = colour_cells(g, q, mask, c_star);
  cv::Mat map = canvas(cv::Rect(left, top, W, H));
  cv::resize(cells, map, cv::Size(W, H), 0, 0, W >= g.nx ? cv::INTER_NEAREST : cv::INTER_AREA);
  draw_overlay(map, MapFrame{g.xmin, ymax, ppm}, overlay);
  cv::rectangle(canvas, cv::Rect(left - 1, top - 1, W + 2, H + 2), kBlack, 1);

  // Axes: ticks every 5 m (coarser when they would crowd), labels in metres.
  double step = 5.0;
  while (step * ppm < 40.0) step *= 2.0;
  for (double x = std::ceil(g.xmin / step - 1e-9) * step; x <= g.xmin + width_m + 1e-9; x += step) {
    const int px = left + static_cast<int>(std::lround((x - g.xmin) * ppm));
    cv::line(canvas, {px, top + H}, {px, top + H + 5}, kBlack, 1);
    const std::string s = tick_label(x);
    put_text(canvas, s, {px - text_size(s, kFontScale).width / 2, top + H + 20});
  }
  for (double y = std::ceil(g.ymin / step - 1e-9) * step; y <= ymax + 1e-9; y += step) {
    const int py = top + static_cast<int>(std::lround((ymax - y) * ppm));
    cv::line(canvas, {left - 6, py}, {left - 1, py}, kBlack, 1);
    const std::string s = tick_label(y);
    const cv::Size ts = text_size(s, kFontScale);
    put_text(canvas, s, {left - 9 - ts.width, py + ts.height / 2});
  }
  const std::string xl = "x [m]";
  put_text(canvas, xl, {left + W / 2 - text_size(xl, kFontScale).width / 2, top + H + 40});
  put_text(canvas, "y [m]", {std::max(2, left - 45), top - 10});

  // Colour bar: 0 at the bottom, C* at the top.
  const int bx = left + W + bar_gap;
  cv::Mat ramp(H, 1, CV_8UC1);
  for (int r = 0; r < H; ++r) {
    ramp.at<std::uint8_t>(r, 0) =
        static_cast<std::uint8_t>(H > 1 ? std::lround(255.0 * (H - 1 - r) / (H - 1)) : 255);
  }
  cv::Mat ramp_bgr;
  cv::applyColorMap(ramp, ramp_bgr, cv::COLORMAP_JET);
  cv::Mat bar = canvas(cv::Rect(bx, top, bar_w, H));
  cv::resize(ramp_bgr, bar, cv::Size(bar_w, H), 0, 0, cv::INTER_NEAREST);
  cv::rectangle(canvas, cv::Rect(bx - 1, top - 1, bar_w + 2, H + 2), kBlack, 1);
  const int label_x = bx + bar_w + 6;
  const int text_h = text_size(cstar_label, kFontScale).height;
  put_text(canvas, cstar_label, {label_x, top + text_h});
  put_text(canvas, "0", {label_x, top + H});
  label_ticks(colour_bar_ticks(c_star), c_star, top, H, text_h, top + text_h, top + H - text_h,
              [&](double v, int y, bool labelled) {
                cv::line(canvas, {bx + bar_w, y}, {bx + bar_w + 4, y}, kBlack, 1);
                if (labelled) put_text(canvas, colour_bar_label(v), {label_x, y + text_h / 2});
              });
  put_text(canvas, "Q", {bx + 3, top - 10});

  put_text(canvas, title, {10, 24}, kTitleScale);

  std::vector<std::uint8_t> png;
  bool ok = false;
  std::string reason = "PNG encoding failed";
  try {
    ok = cv::imencode(".png", canvas, png);
  } catch (const cv::Exception& e) {
    reason = e.what();
  }
  if (!ok) throw std::runtime_error("cannot write '" + file.string() + "': " + reason);
  write_file_atomic(file, std::string(png.begin(), png.end()));
}

std::vector<double> colour_bar_ticks(double c_star) {
  if (!(c_star > 0.0) || !std::isfinite(c_star))
    throw std::invalid_argument("colour bar: C* must be positive and finite");
  // Ticks n * step up to a quarter step below C*, so that none crowds C*'s own label.
  auto count = [&](double step) { return static_cast<int>(std::floor(c_star / step - 0.25)); };
  const double p = std::pow(10.0, std::floor(std::log10(c_star)));
  double best = 0.0;
  int best_n = 0;
  for (double decade : {p / 10.0, p}) {
    for (double k : {1.0, 2.0, 2.5, 5.0}) {
      const double step = k * decade;
      const int n = count(step);
      if (n < 3 || n > 6) continue;
      if (best_n == 0 || std::abs(n - 4) < std::abs(best_n - 4) ||
          (std::abs(n - 4) == std::abs(best_n - 4) && n < best_n)) {
        best = step;
        best_n = n;
      }
    }
  }
  std::vector<double> ticks;
  if (best_n == 0) {  // not met for any C* (one of the steps always fits): quarters
    for (int k = 1; k <= 3; ++k) ticks.push_back(c_star * k / 4.0);
    return ticks;
  }
  for (int n = 1; n <= best_n; ++n) ticks.push_back(n * best);
  return ticks;
}

std::string colour_bar_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

BgrImage read_image_bgr(const std::filesystem::path& file) {
  cv::Mat img;
  std::string reason = "not a readable image";
  try {
    img = cv::imread(file.string(), cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    reason = e.what();
  }
  if (img.empty()) throw std::runtime_error("cannot read '" + file.string() + "': " + reason);
  if (!img.isContinuous()) img = img.clone();
  return {img.cols, img.rows, std::vector<std::uint8_t>(img.datastart, img.dataend)};
}

}  // namespace covsim
