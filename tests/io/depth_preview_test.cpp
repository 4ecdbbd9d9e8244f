// The depth preview: its size, black where nothing was seen, the colour bar running from the
// near colour to the far one with lightness falling, and the image's colours those of the bar.
#include "covsim/io/depth_preview.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <ostream>

namespace covsim {
namespace {

struct Bgr {
  int b, g, r;
  bool operator==(const Bgr& o) const { return b == o.b && g == o.g && r == o.r; }
  bool operator!=(const Bgr& o) const { return !(*this == o); }
};

void PrintTo(const Bgr& c, std::ostream* os) {
  *os << "bgr(" << c.b << ", " << c.g << ", " << c.r << ")";
}

Bgr at(const BgrImage& img, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * img.width + x) * 3;
  return {img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]};
}

double lightness(const Bgr& c) { return 0.114 * c.b + 0.587 * c.g + 0.299 * c.r; }

// width x 1 depths rising left to right from near to far, then rows of no return.
DepthImage ramp(int width, int height, double near, double far) {
  DepthImage d{width, height, {}};
  d.pixels.assign(d.value_count(), 0.0f);
  for (int x = 0; x < width; ++x) {
    d.pixels[static_cast<std::size_t>(x)] =
        static_cast<float>(near + (far - near) * x / (width - 1));
  }
  return d;
}

constexpr int kBarRow = 7;  // a row of the bar inside the legend strip

TEST(DepthPreview, AppendsTheLegendBelowTheImage) {
  BgrImage out;
  depth_preview(ramp(160, 90, 1.0, 10.0), 12.0, out);
  EXPECT_EQ(out.width, 160);
  EXPECT_EQ(out.height, 90 + kDepthLegendHeight);
  EXPECT_EQ(out.pixels.size(), out.value_count());
}

TEST(DepthPreview, NoReturnIsBlackAndNothingElseIs) {
  DepthImage d = ramp(64, 4, 0.5, 30.0);
  d.pixels[64 + 3] = std::numeric_limits<float>::quiet_NaN();
  d.pixels[64 + 4] = -1.0f;
  d.pixels[64 + 5] = 100.0f;  // past max_m: the far colour, not black
  BgrImage out;
  depth_preview(d, 30.0, out);
  for (int x = 0; x < 64; ++x) EXPECT_NE(at(out, x, 0), (Bgr{0, 0, 0})) << x;
  EXPECT_EQ(at(out, 0, 1), (Bgr{0, 0, 0}));
  EXPECT_EQ(at(out, 3, 1), (Bgr{0, 0, 0})) << "NaN";
  EXPECT_EQ(at(out, 4, 1), (Bgr{0, 0, 0})) << "negative";
  EXPECT_EQ(at(out, 5, 1), at(out, 63, 0)) << "past max_m: the far colour";
  EXPECT_EQ(at(out, 10, 3), (Bgr{0, 0, 0}));
}

TEST(DepthPreview, BarRunsFromNearToFarWithFallingLightness) {
  BgrImage out;
  const int w = 200, h = 50;
  depth_preview(ramp(w, h, 0.01, 20.0), 20.0, out);
  const int y = h + kBarRow;
  const Bgr near = at(out, 8, y), far = at(out, w - 9, y);
  EXPECT_GT(lightness(near), lightness(far) + 100) << "near bright, far dark";
  double previous = lightness(near) + 1e-9;
  for (int x = 8; x <= w - 9; ++x) {
    const double l = lightness(at(out, x, y));
    EXPECT_LE(l, previous + 1.0) << "x " << x;  // VIRIDIS: lightness monotone, to rounding
    previous = l;
  }
  // The image's nearest and farthest pixels have the bar's end colours.
  EXPECT_EQ(at(out, 0, 0), near);
  EXPECT_EQ(at(out, w - 1, 0), far);
  // The bar lies on the legend's dark grey, with light tick labels below it.
  EXPECT_EQ(at(out, 2, y), (Bgr{48, 48, 48}));
  int light = 0;
  for (int x = 0; x < w; ++x) {
    for (int yy = h + 16; yy < h + kDepthLegendHeight; ++yy)
      light += lightness(at(out, x, yy)) > 150;
  }
  EXPECT_GT(light, 20) << "labels drawn";
}

TEST(DepthPreview, BadInputThrows) {
  BgrImage out;
  EXPECT_THROW(depth_preview(DepthImage{}, 10.0, out), std::invalid_argument);
  DepthImage d = ramp(8, 8, 1.0, 2.0);
  EXPECT_THROW(depth_preview(d, 0.0, out), std::invalid_argument);
  EXPECT_THROW(depth_preview(d, std::numeric_limits<double>::infinity(), out),
               std::invalid_argument);
  d.pixels.pop_back();
  EXPECT_THROW(depth_preview(d, 10.0, out), std::invalid_argument);
}

}  // namespace
}  // namespace covsim
