// Heatmap overlays of the isotropic baseline: a disk footprint is drawn as its circle.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "covsim/io/heatmap.hpp"
#include "support/files.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

struct Box {
  int c0, c1, r0, r1;  // columns and rows of the pixels that differ, inclusive
};

// The pixels the footprint outline adds to a heatmap of a robot at (10, 10) heading +x.
Box outline_box(const SensingParams& sp) {
  const TempDir dir("heatmap_disk");
  Grid g;
  g.h = 0.5;
  g.nx = 40;
  g.ny = 40;
  const std::vector<float> q(static_cast<std::size_t>(g.nx * g.ny), 0.0f);
  HeatmapOverlay o;
  o.robots = {{10.0, 10.0, 0.0}};
  o.sensing = sp;
  std::vector<BgrImage> img;
  for (const bool draw : {false, true}) {
    o.draw_footprints = draw;
    const fs::path file = dir.path() / (draw ? "with.png" : "without.png");
    write_heatmap_png(file, g, q, {}, 0.7, o, 10, "t");
    img.push_back(read_image_bgr(file));
  }
  Box b{img[0].width, -1, img[0].height, -1};
  for (int r = 0; r < img[0].height; ++r) {
    for (int c = 0; c < img[0].width; ++c) {
      const std::size_t i = (static_cast<std::size_t>(r) * img[0].width + c) * 3;
      if (std::equal(&img[0].pixels[i], &img[0].pixels[i] + 3, &img[1].pixels[i])) continue;
      b = {std::min(b.c0, c), std::max(b.c1, c), std::min(b.r0, r), std::max(b.r1, r)};
    }
  }
  return b;
}

TEST(HeatmapDisk, DrawsTheDisksCircleAroundTheRobot) {
  SensingParams disk;
  disk.shape = FootprintShape::disk;
  const Box d = outline_box(disk);
  const Box c = outline_box(SensingParams{});
  const double diameter = 2.0 * disk_radius(disk) * 10.0;  // 49 px at 10 px/m
  EXPECT_NEAR(d.c1 - d.c0, diameter, 4.0);
  EXPECT_NEAR(d.r1 - d.r0, diameter, 4.0);
  // Centred on the robot, which the cone's arc has R = 6 m (60 px) ahead of it.
  EXPECT_NEAR(c.c1 - c.c0, 60.0, 4.0);
  EXPECT_NEAR(0.5 * (d.c0 + d.c1), c.c1 - 60.0, 3.0);
  EXPECT_NEAR(0.5 * (d.r0 + d.r1), 0.5 * (c.r0 + c.r1), 2.0);
}

}  // namespace
}  // namespace covsim
