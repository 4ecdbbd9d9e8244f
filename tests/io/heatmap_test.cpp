#include "io/heatmap.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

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
