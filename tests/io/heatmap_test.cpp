#include "covsim/io/heatmap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <utility>

#include "support/files.hpp"

namespace fs = std::filesystem;
using namespace covsim;

namespace {

Grid grid(int nx, int ny, double h = 0.5) {
  Grid g;
  g.xmin = 0.0;
  g.ymin = 0.0;
  g.h = h;
  g.nx = nx;
  g.ny = ny;
  return g;
}

struct Bgr {
  int b, g, r;
};
Bgr pixel(const BgrImage& img, int row, int col) {
  const std::size_t i = (static_cast<std::size_t>(row) * img.width + col) * 3;
  return {img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]};
}

TEST(Heatmap, ZeroIsDarkBlueAndCStarOrMoreIsDarkRed) {
  const Grid g = grid(3, 1);
  const std::vector<float> q = {0.0f, 50.0f, 80.0f};
  const BgrImage img = heatmap_bgr(g, q, {}, 50.0);
  ASSERT_EQ(img.width, 3);
  ASSERT_EQ(img.height, 1);
  ASSERT_EQ(img.pixels.size(), 9u);
  const Bgr zero = pixel(img, 0, 0);
  EXPECT_GT(zero.b, 100);
  EXPECT_LT(zero.g, 30);
  EXPECT_LT(zero.r, 30);
  for (int col : {1, 2}) {
    const Bgr full = pixel(img, 0, col);
    EXPECT_GT(full.r, 100) << col;
    EXPECT_LT(full.g, 30) << col;
    EXPECT_LT(full.b, 30) << col;
  }
  // Saturation: C* and above look the same; negative values look like zero.
  EXPECT_EQ(pixel(img, 0, 1).r, pixel(img, 0, 2).r);
  const BgrImage neg = heatmap_bgr(grid(1, 1), {-5.0f}, {}, 50.0);
  EXPECT_EQ(neg.pixels[0], img.pixels[0]);
  EXPECT_EQ(neg.pixels[2], img.pixels[2]);
}

TEST(Heatmap, HalfOfCStarIsGreenish) {
  const BgrImage img = heatmap_bgr(grid(1, 1), {25.0f}, {}, 50.0);
  EXPECT_GT(img.pixels[1], 200);  // G dominant in the middle of JET
}

TEST(Heatmap, HighYIsAtTheTop) {
  const Grid g = grid(2, 4);
  std::vector<float> q(8, 0.0f);
  q[g.index(1, 3)] = 50.0f;  // top-right cell
  const BgrImage img = heatmap_bgr(g, q, {}, 50.0);
  ASSERT_EQ(img.width, 2);
  ASSERT_EQ(img.height, 4);
  EXPECT_GT(pixel(img, 0, 1).r, 100);  // row 0 is the top
  EXPECT_GT(pixel(img, 3, 1).b, 100);
  EXPECT_GT(pixel(img, 0, 0).b, 100);
}

TEST(Heatmap, MaskedCellsAreGrey) {
  const Grid g = grid(2, 1);
  const BgrImage img = heatmap_bgr(g, {0.0f, 0.0f}, {1, 0}, 50.0);
  const Bgr masked = pixel(img, 0, 1);
  EXPECT_EQ(masked.b, masked.g);
  EXPECT_EQ(masked.g, masked.r);
  EXPECT_NE(pixel(img, 0, 0).g, masked.g);
}

TEST(Heatmap, RejectsMismatchedSizes) {
  EXPECT_THROW(heatmap_bgr(grid(2, 2), {1.0f}, {}, 50.0), std::invalid_argument);
  EXPECT_THROW(heatmap_bgr(grid(1, 1), {1.0f}, {1, 1}, 50.0), std::invalid_argument);
  EXPECT_THROW(heatmap_bgr(grid(1, 1), {1.0f}, {}, 0.0), std::invalid_argument);
}

TEST(Heatmap, WritesAPngWithTheMapAndItsDecorations) {
  const TempDir temp("heatmap_png");
  const fs::path& dir = temp.path();
  const Grid g = grid(40, 20);  // 20 m x 10 m
  std::vector<float> q(g.nx * g.ny, 0.0f);
  for (int ix = 0; ix < g.nx; ++ix) q[g.index(ix, g.ny - 1)] = 100.0f;  // top row saturated
  std::vector<std::uint8_t> mask(q.size(), 1);
  HeatmapOverlay o;
  o.robots = {{5.0, 5.0, 0.5}};
  Obstacle ob;
  ob.centre = {15.0, 5.0};
  ob.radius = 1.0;
  o.obstacles = {ob};
  o.waypoints = {{10.0, 2.0}};
  const fs::path file = dir / "heatmap_final.png";
  write_heatmap_png(file, g, q, mask, 50.0, o, 10, "t = 3 s");
  const BgrImage img = read_image_bgr(file);
  ASSERT_EQ(img.pixels.size(), static_cast<std::size_t>(img.width) * img.height * 3);
  EXPECT_GE(img.width, 200);  // the map is 200 x 100 pixels, plus margins
  EXPECT_GE(img.height, 100);
  EXPECT_LT(img.width, 200 + 300);
  EXPECT_LT(img.height, 100 + 200);
  // Dark red (the saturated top map row) only in the upper half, apart from the colour bar.
  int red_top = 0, red_bottom = 0;
  for (int r = 0; r < img.height; ++r) {
    for (int c = 0; c < img.width / 2; ++c) {  // inside the map, left of the colour bar
      const std::uint8_t* p = &img.pixels[(static_cast<std::size_t>(r) * img.width + c) * 3];
      if (p[2] > 100 && p[1] < 30 && p[0] < 30) ++(r < img.height / 2 ? red_top : red_bottom);
    }
  }
  EXPECT_GT(red_top, 150);
  EXPECT_EQ(red_bottom, 0);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

// A 20 m x 10 m heatmap at 10 px/m of Q = 0 with `o` over it: the map's pixel (left, top) is
// the image's (60, 50).
BgrImage overlay_image(const HeatmapOverlay& o, const std::string& name) {
  const TempDir temp("heatmap_" + name);
  const Grid g = grid(40, 20);
  const fs::path file = temp.path() / "heatmap.png";
  write_heatmap_png(file, g, std::vector<float>(g.nx * g.ny, 0.0f), {}, 50.0, o, 10, "t");
  return read_image_bgr(file);
}

bool is_colour(const Bgr& p, const Eigen::Vector3f& rgb, double tolerance = 1.5) {
  return std::abs(p.r - 255.0 * rgb.x()) <= tolerance &&
         std::abs(p.g - 255.0 * rgb.y()) <= tolerance &&
         std::abs(p.b - 255.0 * rgb.z()) <= tolerance;
}

// The image pixel of world point (x, y) on overlay_image's map.
std::pair<int, int> image_px(double x, double y) {
  return {60 + static_cast<int>(std::lround(x * 10)),
          50 + static_cast<int>(std::lround((10 - y) * 10))};
}

TEST(Heatmap, EachRobotsIdIsDrawnBesideItOnATagOfItsColour) {
  HeatmapOverlay o;
  o.draw_footprints = false;
  // Robot 1 heads up and right, and sits by the map's top edge: its tag goes elsewhere.
  o.robots = {{5.0, 5.0, 0.0}, {15.0, 9.5, 0.7}};
  o.robot_colours = {{0.84f, 0.15f, 0.16f}, {0.17f, 0.63f, 0.17f}};
  const BgrImage bare = overlay_image(o, "ids_bare");
  o.robot_labels = {"0", "1"};
  const BgrImage labelled = overlay_image(o, "ids");
  ASSERT_EQ(bare.pixels.size(), labelled.pixels.size());
  int near[2] = {0, 0}, own_colour[2] = {0, 0}, elsewhere = 0;
  for (int r = 0; r < bare.height; ++r) {
    for (int c = 0; c < bare.width; ++c) {
      const Bgr a = pixel(bare, r, c), b = pixel(labelled, r, c);
      if (a.b == b.b && a.g == b.g && a.r == b.r) continue;
      bool found = false;
      for (int i = 0; i < 2; ++i) {
        const auto [x, y] = image_px(o.robots[i].x, o.robots[i].y);
        if (std::abs(c - x) > 30 || std::abs(r - y) > 30) continue;
        found = true;
        ++near[i];
        own_colour[i] += is_colour(b, o.robot_colours[i]);
      }
      elsewhere += !found;
    }
  }
  EXPECT_EQ(elsewhere, 0);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(near[i], 40) << "robot " << i << " has no id";
    EXPECT_GT(own_colour[i], 20) << "robot " << i << "'s id is not on its colour";
  }
  // The bodies are filled with their robots' colours.
  const auto [x0, y0] = image_px(5.0, 5.0);
  EXPECT_TRUE(is_colour(pixel(labelled, y0, x0), o.robot_colours[0]));
  // Labels or colours that do not match the robots are refused.
  o.robot_labels = {"0"};
  EXPECT_THROW(overlay_image(o, "ids_mismatch"), std::invalid_argument);
}

TEST(Heatmap, ObstaclesAreDiscsOfTheOverviewsColour) {
  HeatmapOverlay o;
  Obstacle ob;
  ob.centre = {15.0, 5.0};
  ob.radius = 1.0;
  o.obstacles = {ob};
  const auto [x, y] = image_px(15.0, 5.0);
  const auto [ex, ey] = image_px(15.0, 5.9);  // near the edge: no dark ring
  for (const Eigen::Vector3f& rgb :
       {Eigen::Vector3f(0.55f, 0.47f, 0.38f), Eigen::Vector3f(0.2f, 0.9f, 0.4f)}) {
    o.obstacle_colour = rgb;
    const BgrImage img = overlay_image(o, "obstacle");
    EXPECT_TRUE(is_colour(pixel(img, y, x), rgb));
    EXPECT_TRUE(is_colour(pixel(img, ey, ex), rgb));
  }
  EXPECT_NEAR(HeatmapOverlay{}.obstacle_colour.x(), 0.55f, 1e-6);  // the default cylinder's
}

void expect_ticks(double c_star, const std::vector<double>& want) {
  const std::vector<double> got = colour_bar_ticks(c_star);
  ASSERT_EQ(got.size(), want.size()) << "C* = " << c_star;
  for (std::size_t k = 0; k < want.size(); ++k) EXPECT_NEAR(got[k], want[k], 1e-12) << c_star;
}

TEST(ColourBarTicks, NiceValuesBetweenZeroAndCStar) {
  expect_ticks(0.7, {0.2, 0.4, 0.6});
  expect_ticks(1.0, {0.2, 0.4, 0.6, 0.8});
  expect_ticks(50.0, {10, 20, 30, 40});
  expect_ticks(0.61, {0.1, 0.2, 0.3, 0.4, 0.5});  // 0.6 would sit on C*'s label
  EXPECT_EQ(colour_bar_label(0.6000000000000001), "0.6");
  EXPECT_EQ(colour_bar_label(0.25), "0.25");
  EXPECT_EQ(colour_bar_label(40), "40");
  EXPECT_THROW(colour_bar_ticks(0.0), std::invalid_argument);
  EXPECT_THROW(colour_bar_ticks(std::nan("")), std::invalid_argument);
}

TEST(ColourBarTicks, ThreeToSixMultiplesOfANiceStepForAnyCStar) {
  for (double c = 0.013; c < 2000.0; c *= 1.07) {
    const std::vector<double> t = colour_bar_ticks(c);
    ASSERT_GE(t.size(), 3u) << c;
    ASSERT_LE(t.size(), 6u) << c;
    const double step = t[0];
    const double p = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    const double k = step / p;
    EXPECT_TRUE(std::abs(k - 1) < 1e-9 || std::abs(k - 2) < 1e-9 || std::abs(k - 2.5) < 1e-9 ||
                std::abs(k - 5) < 1e-9)
        << c << ": step " << step;
    for (std::size_t i = 0; i < t.size(); ++i)
      EXPECT_NEAR(t[i], static_cast<double>(i + 1) * step, 1e-9 * c) << c;
    EXPECT_LE(t.back(), c - step / 4 + 1e-9 * c) << c;
  }
}

TEST(Heatmap, ColourBarIsTickedAtTheNiceValues) {
  const TempDir temp("heatmap_ticks");
  const fs::path& dir = temp.path();
  const Grid g = grid(40, 40);  // 20 m x 20 m: 200 x 200 pixels at 10 px/m
  const fs::path file = dir / "heatmap.png";
  write_heatmap_png(file, g, std::vector<float>(g.nx * g.ny, 0.0f), {}, 0.7, {}, 10, "t");
  const BgrImage img = read_image_bgr(file);
  // The map starts 60 px from the left and 50 from the top; the bar 18 px right of it, 18 wide.
  const int top = 50, H = 200, x = 60 + 200 + 18 + 18 + 2;
  std::vector<int> rows;
  for (int r = 0; r < img.height; ++r) {
    const Bgr p = pixel(img, r, x);
    if (p.b < 80 && p.g < 80 && p.r < 80) rows.push_back(r);
  }
  const std::vector<double> want = {0.2, 0.4, 0.6};
  ASSERT_EQ(rows.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    EXPECT_NEAR(rows[k], top + (H - 1) * (1.0 - want[want.size() - 1 - k] / 0.7), 1.0) << k;
    // Each is labelled: dark text just right of the tick, around its row.
    int ink = 0;
    for (int r = rows[k] - 5; r <= rows[k] + 5; ++r) {
      for (int c = x + 6; c < x + 26; ++c) ink += pixel(img, r, c).g < 100;
    }
    EXPECT_GT(ink, 5) << "tick " << k << " has no label";
  }
}

TEST(Heatmap, ReadImageOfAMissingFileThrowsNamingIt) {
  const fs::path file = fs::temp_directory_path() / "covsim_no_such_image.png";
  try {
    read_image_bgr(file);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

TEST(Heatmap, UnwritablePathThrowsNamingTheFile) {
  const TempDir temp("heatmap_unwritable");
  const fs::path& dir = temp.path();
  std::ofstream(dir / "file") << "x";
  const fs::path file = dir / "file" / "heatmap.png";
  const Grid g = grid(4, 4);
  try {
    write_heatmap_png(file, g, std::vector<float>(16, 1.0f), {}, 50.0, {}, 10, "x");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

}  // namespace
