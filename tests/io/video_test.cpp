#include "io/video.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>

#include "io/heatmap.hpp"

namespace fs = std::filesystem;
using namespace covsim;

namespace {

class VideoIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() / ("covsim_video_" + std::string(info->test_suite_name()) +
                                         "_" + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  fs::path root_;
};

class PngSequenceTest : public VideoIoTest {};
class DepthPngTest : public VideoIoTest {};
class VideoFileTest : public VideoIoTest {};

// A w x h frame: a gradient background and a 16 x 16 square whose top left is (x, y).
BgrImage square_frame(int w, int h, int x, int y) {
  BgrImage img{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 3)};
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const std::size_t i = (static_cast<std::size_t>(r) * w + c) * 3;
      const bool in = c >= x && c < x + 16 && r >= y && r < y + 16;
      img.pixels[i] = static_cast<std::uint8_t>(in ? 255 : c % 256);
      img.pixels[i + 1] = static_cast<std::uint8_t>(in ? 255 : r % 256);
      img.pixels[i + 2] = static_cast<std::uint8_t>(in ? 0 : 64);
    }
  }
  return img;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST_F(PngSequenceTest, WritesNumberedFilesThatReadBack) {
  const fs::path dir = root_ / "frames" / "robot_0";
  PngSequence seq(dir);
  EXPECT_TRUE(fs::is_directory(dir));
  std::vector<BgrImage> written;
  for (int k = 0; k < 3; ++k) {
    written.push_back(square_frame(40, 30, 5 * k, 3 * k));
    seq.write(written.back());
  }
  EXPECT_EQ(seq.frames(), 3);
  EXPECT_EQ(seq.file(1), dir / "000001.png");
  for (int k = 0; k < 3; ++k) {
    const fs::path f = dir / ("00000" + std::to_string(k) + ".png");
    ASSERT_TRUE(fs::exists(f)) << f;
    const BgrImage img = read_image_bgr(f);
    EXPECT_EQ(img.width, 40);
    EXPECT_EQ(img.height, 30);
    EXPECT_EQ(img.pixels, written[static_cast<std::size_t>(k)].pixels) << f;
  }
  EXPECT_FALSE(fs::exists(dir / "000003.png"));
  // Only the frames: no temporary files left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 3);
}

TEST_F(PngSequenceTest, WrongFramesThrowAndAreNotCounted) {
  PngSequence seq(root_ / "f");
  const BgrImage a = square_frame(40, 30, 0, 0);
  seq.write(a);
  const BgrImage b = square_frame(41, 30, 0, 0);
  const std::string msg = error_of([&] { seq.write(b); });
  EXPECT_TRUE(contains(msg, "000001.png")) << msg;
  EXPECT_TRUE(contains(msg, "41x30")) << msg;
  EXPECT_THROW(seq.write(BgrImage{40, 30, b.pixels}),
               std::runtime_error);  // buffer length != 40*30*3
  EXPECT_THROW(seq.write(BgrImage{40, 30, {}}), std::runtime_error);
  EXPECT_THROW(seq.write(BgrImage{0, 30, a.pixels}), std::runtime_error);
  EXPECT_EQ(seq.frames(), 1);
  EXPECT_FALSE(fs::exists(root_ / "f" / "000001.png"));
  seq.write(a);
  EXPECT_EQ(seq.frames(), 2);
  EXPECT_TRUE(fs::exists(root_ / "f" / "000001.png"));
}

TEST_F(PngSequenceTest, UncreatableFolderThrowsNamingIt) {
  std::ofstream(root_ / "blocker") << "x";
  const std::string msg = error_of([&] { PngSequence seq(root_ / "blocker" / "frames"); });
  EXPECT_TRUE(contains(msg, (root_ / "blocker" / "frames").string())) << msg;
}

TEST_F(DepthPngTest, RoundTripInMillimetres) {
  const int w = 5;
  const int h = 2;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> metres = {0.0f,   1.0f,  2.5004f, 0.0006f, 65.535f,  //
                                     100.0f, -1.0f, nan,     inf,     0.0001f};
  const fs::path f = root_ / "depth" / "000000.png";
  fs::create_directories(f.parent_path());
  write_depth_png(f, DepthImage{w, h, metres});
  const DepthMmImage mm = read_depth_png(f);
  EXPECT_EQ(mm.width, w);
  EXPECT_EQ(mm.height, h);
  const std::vector<std::uint16_t> expected = {0, 1000, 2500, 1, 65535, 65535, 0, 0, 0, 1};
  EXPECT_EQ(mm.pixels, expected);
  EXPECT_THROW(write_depth_png(f, DepthImage{3, 3, metres}), std::invalid_argument);
  EXPECT_THROW(write_depth_png(f, DepthImage{0, 10, metres}), std::invalid_argument);
}

TEST_F(DepthPngTest, ReadRejectsColourImagesAndMissingFiles) {
  PngSequence seq(root_);
  seq.write(square_frame(8, 8, 0, 0));
  EXPECT_THROW(read_depth_png(seq.file(0)), std::runtime_error);
  const std::string msg = error_of([&] { read_depth_png(root_ / "none.png"); });
  EXPECT_TRUE(contains(msg, "none.png")) << msg;
}

TEST_F(VideoFileTest, MovingSquareWritesAndVerifies) {
  VideoFile video(root_ / "video" / "robots.mp4", 160, 120, 10.0);
  const std::string codec = video.codec();
  EXPECT_TRUE(codec == "avc1" || codec == "mp4v" || codec == "MJPG") << codec;
  EXPECT_EQ(video.path().extension(), codec == "MJPG" ? ".avi" : ".mp4");
  EXPECT_EQ(video.encoded_width(), 160);
  EXPECT_EQ(video.encoded_height(), 120);
  for (int k = 0; k < 20; ++k) {
    video.write(square_frame(160, 120, 6 * k, 4 * k));
  }
  EXPECT_EQ(video.frames(), 20);
  video.close();
  EXPECT_TRUE(video.closed());
  EXPECT_NO_THROW(video.close());
  // A fallback (codec != avc1) says so; a verified first choice says nothing.
  EXPECT_EQ(video.warning().empty(), codec == "avc1") << video.warning();
  EXPECT_GT(fs::file_size(video.path()), 0u);
  EXPECT_EQ(count_video_frames(video.path()), 20);
  EXPECT_THROW(video.write(square_frame(160, 120, 0, 0)), std::runtime_error);  // closed
  std::cout << "codec " << codec << " via " << video.backend() << ", "
            << fs::file_size(video.path()) << " bytes"
            << (video.warning().empty() ? "" : ", warning: " + video.warning()) << "\n";
}

TEST_F(VideoFileTest, FirstChoiceOfCodecIsTriedFirst) {
  VideoFile video(root_ / "mp4v.mp4", 64, 48, 10.0, "mp4v");
  EXPECT_EQ(video.codec(), "mp4v");  // Debian's OpenCV has it; the fallback codec
  const BgrImage img = square_frame(64, 48, 3, 3);
  for (int k = 0; k < 5; ++k) video.write(img);
  video.close();
  EXPECT_EQ(count_video_frames(video.path()), 5);
  EXPECT_TRUE(contains(error_of([&] { VideoFile bad(root_ / "x.mp4", 64, 48, 10.0, "divx"); }),
                       "unknown codec 'divx'"));
}

TEST_F(VideoFileTest, WrongFrameThrowsNamingFile) {
  VideoFile video(root_ / "v.mp4", 160, 120, 10.0);
  video.write(square_frame(160, 120, 0, 0));
  const BgrImage small = square_frame(80, 60, 0, 0);
  const std::string msg = error_of([&] { video.write(small); });
  EXPECT_TRUE(contains(msg, video.path().string())) << msg;
  EXPECT_TRUE(contains(msg, "80x60")) << msg;
  EXPECT_THROW(video.write(BgrImage{160, 120, small.pixels}), std::runtime_error);  // short buffer
  EXPECT_THROW(video.write(BgrImage{160, 120, {}}), std::runtime_error);
  EXPECT_EQ(video.frames(), 1);
  video.close();
  EXPECT_EQ(count_video_frames(video.path()), 1);
}

TEST_F(VideoFileTest, OddSizeIsPaddedForMp4) {
  VideoFile video(root_ / "odd.mp4", 161, 121, 10.0);
  if (video.codec() == "MJPG") {
    EXPECT_EQ(video.encoded_width(), 161);
  } else {
    EXPECT_EQ(video.encoded_width(), 162);
    EXPECT_EQ(video.encoded_height(), 122);
  }
  for (int k = 0; k < 3; ++k) {
    video.write(square_frame(161, 121, 10 * k, 0));
  }
  video.close();
  EXPECT_EQ(count_video_frames(video.path()), 3);
}

TEST_F(VideoFileTest, UnwritablePathThrowsNamingIt) {
  std::ofstream(root_ / "blocker") << "x";
  const fs::path file = root_ / "blocker" / "v.mp4";
  const std::string msg = error_of([&] { VideoFile video(file, 160, 120, 10.0); });
  EXPECT_TRUE(contains(msg, file.string())) << msg;
  // Folders where the files would go: every codec fails, and each is named.
  fs::create_directories(root_ / "dir.mp4");
  fs::create_directories(root_ / "dir.avi");
  const std::string all = error_of([&] { VideoFile video(root_ / "dir.mp4", 160, 120, 10.0); });
  EXPECT_TRUE(contains(all, (root_ / "dir.mp4").string())) << all;
  for (const char* c : {"avc1", "mp4v", "MJPG"}) EXPECT_TRUE(contains(all, c)) << all;
  EXPECT_TRUE(fs::is_directory(root_ / "dir.mp4"));  // left alone
  EXPECT_THROW(VideoFile(root_ / "v.mp4", 0, 120, 10.0), std::invalid_argument);
  EXPECT_THROW(VideoFile(root_ / "v.mp4", 160, 120, 0.0), std::invalid_argument);
  EXPECT_THROW(count_video_frames(root_ / "none.mp4"), std::runtime_error);
}

TEST(MosaicTest, FiveTilesInThreeColumns) {
  std::vector<BgrImage> images;
  for (int t = 0; t < 5; ++t) {
    BgrImage b{4, 2, std::vector<std::uint8_t>(4 * 2 * 3)};
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 4; ++c) {
        const std::size_t i = (static_cast<std::size_t>(r) * 4 + c) * 3;
        b.pixels[i] = static_cast<std::uint8_t>(10 * (t + 1));
        b.pixels[i + 1] = static_cast<std::uint8_t>(r);
        b.pixels[i + 2] = static_cast<std::uint8_t>(c);
      }
    }
    images.push_back(b);
  }
  std::vector<const BgrImage*> tiles;
  for (const BgrImage& b : images) tiles.push_back(&b);
  BgrImage out;
  mosaic(tiles, out);
  ASSERT_EQ(out.width, 12);
  ASSERT_EQ(out.height, 4);
  ASSERT_EQ(out.pixels.size(), 12u * 4u * 3u);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * out.width + x) * 3;
      const int tile = (y / 2) * 3 + x / 4;
      if (tile >= 5) {
        EXPECT_EQ(out.pixels[i] + out.pixels[i + 1] + out.pixels[i + 2], 0)
            << x << "," << y;  // black padding
      } else {
        EXPECT_EQ(out.pixels[i], 10 * (tile + 1)) << x << "," << y;
        EXPECT_EQ(out.pixels[i + 1], y % 2) << x << "," << y;
        EXPECT_EQ(out.pixels[i + 2], x % 4) << x << "," << y;
      }
    }
  }
  // One tile: itself. Four: 2 x 2.
  mosaic({tiles[0]}, out);
  EXPECT_EQ(out.width, 4);
  EXPECT_EQ(out.height, 2);
  EXPECT_EQ(out.pixels, images[0].pixels);
  mosaic({tiles[0], tiles[1], tiles[2], tiles[3]}, out);
  EXPECT_EQ(out.width, 8);
  EXPECT_EQ(out.height, 4);
}

TEST(MosaicTest, RejectsMismatchedTiles) {
  BgrImage out;
  EXPECT_THROW(mosaic({}, out), std::invalid_argument);
  const BgrImage a{4, 2, std::vector<std::uint8_t>(4 * 2 * 3)};
  const BgrImage b{2, 2, std::vector<std::uint8_t>(2 * 2 * 3)};
  const BgrImage short_b{4, 2, b.pixels};
  EXPECT_THROW(mosaic({&a, &b}, out), std::invalid_argument);
  EXPECT_THROW(mosaic({&a, &short_b}, out), std::invalid_argument);
  EXPECT_THROW(mosaic({&a, nullptr}, out), std::invalid_argument);
}

}  // namespace
