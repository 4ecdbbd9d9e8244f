#include "covsim/io/video.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "covsim/io/heatmap.hpp"
#include "covsim/io/png.hpp"
#include "support/files.hpp"

namespace fs = std::filesystem;
using namespace covsim;

namespace {

class VideoIoTest : public ::testing::Test {
 protected:
  const TempDir temp_{"video_" + test_name()};
  const fs::path root_ = temp_.path();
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

// ISO base media (MP4) boxes: type and payload range, read from the file's bytes.
struct Box {
  std::string type;
  std::size_t begin = 0;  // payload
  std::size_t end = 0;
};

std::uint64_t big_endian(const std::string& d, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | static_cast<unsigned char>(d[at + i]);
  return v;
}

// The boxes directly inside d[begin, end); stops at a box that runs past the end.
std::vector<Box> boxes(const std::string& d, std::size_t begin, std::size_t end) {
  std::vector<Box> out;
  std::size_t at = begin;
  while (at + 8 <= end) {
    std::uint64_t size = big_endian(d, at, 4);
    std::size_t header = 8;
    if (size == 1) {
      size = big_endian(d, at + 8, 8);
      header = 16;
    } else if (size == 0) {
      size = end - at;
    }
    if (size < header || at + size > end) break;
    out.push_back({d.substr(at + 4, 4), at + header, static_cast<std::size_t>(at + size)});
    at += static_cast<std::size_t>(size);
  }
  return out;
}

std::optional<Box> child(const std::string& d, const Box& parent, const std::string& type) {
  for (const Box& b : boxes(d, parent.begin, parent.end)) {
    if (b.type == type) return b;
  }
  return std::nullopt;
}

// What an MP4's moov says: the movie's duration in seconds and the (first) track's size.
struct Mp4Facts {
  std::vector<std::string> top;  // top-level box types in file order
  double duration_s = -1.0;
  int width = 0;
  int height = 0;
};

Mp4Facts mp4_facts(const fs::path& f) {
  const std::string d = read_file(f);
  Mp4Facts r;
  const std::vector<Box> top = boxes(d, 0, d.size());
  const Box* moov = nullptr;
  for (const Box& b : top) {
    r.top.push_back(b.type);
    if (b.type == "moov") moov = &b;
  }
  if (moov == nullptr) return r;
  const std::vector<Box> in_moov = boxes(d, moov->begin, moov->end);
  for (const Box& b : in_moov) {
    if (b.type == "mvhd") {
      const bool v1 = d[b.begin] == 1;
      const std::size_t ts_at = b.begin + (v1 ? 20 : 12);
      const double timescale = static_cast<double>(big_endian(d, ts_at, 4));
      const double duration = static_cast<double>(big_endian(d, ts_at + 4, v1 ? 8 : 4));
      r.duration_s = duration / timescale;
    }
    if (b.type == "trak" && r.width == 0) {
      const std::optional<Box> tkhd = child(d, b, "tkhd");
      if (!tkhd) continue;
      const std::size_t wh_at = tkhd->begin + (d[tkhd->begin] == 1 ? 88 : 76);
      r.width = static_cast<int>(big_endian(d, wh_at, 4) >> 16);  // 16.16 fixed point
      r.height = static_cast<int>(big_endian(d, wh_at + 4, 4) >> 16);
    }
  }
  return r;
}

fs::path partial_of(const fs::path& video) { return fs::path(video.string() + ".partial"); }

TEST_F(VideoFileTest, MovingSquareWritesAndVerifies) {
  VideoFile video(root_ / "video" / "robots.mp4", 160, 120, 10.0);
  // Debian's libavcodec carries libx264: the first choice opens.
  EXPECT_EQ(video.codec(), "avc1");
  EXPECT_EQ(video.backend(), "libx264");
  EXPECT_EQ(video.path(), root_ / "video" / "robots.mp4");
  EXPECT_EQ(video.encoded_width(), 160);
  EXPECT_EQ(video.encoded_height(), 120);
  for (int k = 0; k < 20; ++k) {
    video.write(square_frame(160, 120, 6 * k, 4 * k));
  }
  EXPECT_EQ(video.frames(), 20);
  // Until close() the file exists only under its partial name.
  EXPECT_FALSE(fs::exists(video.path()));
  EXPECT_TRUE(fs::exists(partial_of(video.path())));
  video.close();
  EXPECT_TRUE(video.closed());
  EXPECT_NO_THROW(video.close());
  EXPECT_TRUE(video.warning().empty()) << video.warning();
  EXPECT_FALSE(fs::exists(partial_of(video.path())));
  EXPECT_GT(fs::file_size(video.path()), 0u);
  EXPECT_EQ(count_video_frames(video.path()), 20);
  const Mp4Facts mp4 = mp4_facts(video.path());
  EXPECT_EQ(mp4.width, 160);
  EXPECT_EQ(mp4.height, 120);
  EXPECT_NEAR(mp4.duration_s, 2.0, 0.1);
  EXPECT_THROW(video.write(square_frame(160, 120, 0, 0)), std::runtime_error);  // closed
  std::cout << "codec " << video.codec() << " via " << video.backend() << ", "
            << fs::file_size(video.path()) << " bytes\n";
}

TEST_F(VideoFileTest, FirstChoiceOfCodecIsTriedFirst) {
  VideoFile mp4v(root_ / "mp4v.mp4", 64, 48, 10.0, "mp4v");
  EXPECT_EQ(mp4v.codec(), "mp4v");
  EXPECT_EQ(mp4v.backend(), "mpeg4");
  const BgrImage img = square_frame(64, 48, 3, 3);
  for (int k = 0; k < 5; ++k) mp4v.write(img);
  mp4v.close();
  EXPECT_TRUE(mp4v.warning().empty()) << mp4v.warning();
  EXPECT_EQ(count_video_frames(mp4v.path()), 5);
  // Motion-JPEG goes into .avi whatever the name asked, and takes odd sizes as they are.
  VideoFile mjpg(root_ / "mjpg.mp4", 63, 47, 10.0, "MJPG");
  EXPECT_EQ(mjpg.codec(), "MJPG");
  EXPECT_EQ(mjpg.path(), root_ / "mjpg.avi");
  EXPECT_EQ(mjpg.encoded_width(), 63);
  EXPECT_EQ(mjpg.encoded_height(), 47);
  for (int k = 0; k < 4; ++k) mjpg.write(square_frame(63, 47, k, k));
  mjpg.close();
  EXPECT_TRUE(mjpg.warning().empty()) << mjpg.warning();
  EXPECT_EQ(count_video_frames(mjpg.path()), 4);
  EXPECT_FALSE(fs::exists(root_ / "mjpg.mp4"));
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
  for (const char* codec : {"avc1", "mp4v"}) {
    VideoFile video(root_ / (std::string(codec) + ".mp4"), 161, 121, 10.0, codec);
    EXPECT_EQ(video.width(), 161);
    EXPECT_EQ(video.encoded_width(), 162) << codec;
    EXPECT_EQ(video.encoded_height(), 122) << codec;
    for (int k = 0; k < 3; ++k) video.write(square_frame(161, 121, 10 * k, 0));
    video.close();
    EXPECT_TRUE(video.warning().empty()) << video.warning();
    EXPECT_EQ(count_video_frames(video.path()), 3) << codec;
    const Mp4Facts mp4 = mp4_facts(video.path());
    EXPECT_EQ(mp4.width, 162) << codec;
    EXPECT_EQ(mp4.height, 122) << codec;
  }
}

TEST_F(VideoFileTest, Mp4IndexComesFirst) {
  for (const char* codec : {"avc1", "mp4v"}) {
    VideoFile video(root_ / (std::string(codec) + ".mp4"), 96, 64, 10.0, codec);
    for (int k = 0; k < 30; ++k) video.write(square_frame(96, 64, 2 * k, k));
    video.close();
    const std::vector<std::string> top = mp4_facts(video.path()).top;
    ASSERT_GE(top.size(), 3u) << codec;
    EXPECT_EQ(top[0], "ftyp") << codec;
    EXPECT_EQ(top[1], "moov") << codec;  // fast start: the index before the media data
    const auto mdat = std::find(top.begin(), top.end(), "mdat");
    EXPECT_NE(mdat, top.end()) << codec;
    EXPECT_EQ(std::count(top.begin(), top.end(), "moov"), 1) << codec;
  }
}

TEST_F(VideoFileTest, FractionalFrameRatesLastFramesOverFps) {
  struct Case {
    double fps;
    int frames;
  };
  for (const Case c : {Case{0.5, 4}, Case{2.5, 10}, Case{29.97, 30}, Case{240.0, 48}}) {
    for (const char* codec : {"avc1", "mp4v"}) {
      VideoFile video(root_ / "rate.mp4", 64, 48, c.fps, codec);
      EXPECT_EQ(video.fps(), c.fps);
      for (int k = 0; k < c.frames; ++k) video.write(square_frame(64, 48, k, k));
      video.close();
      const double expected = c.frames / c.fps;
      EXPECT_NEAR(mp4_facts(video.path()).duration_s, expected, 1.0 / c.fps)
          << codec << " at " << c.fps << " fps";
      EXPECT_EQ(count_video_frames(video.path()), c.frames) << codec << " at " << c.fps;
    }
  }
}

TEST_F(VideoFileTest, GoneWithoutCloseLeavesNoFile) {
  const fs::path file = root_ / "dropped.mp4";
  {
    VideoFile video(file, 64, 48, 10.0);
    for (int k = 0; k < 12; ++k) video.write(square_frame(64, 48, k, k));
  }
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(fs::exists(partial_of(file)));
  // Moved onto, the open file goes too; the moved one carries on.
  VideoFile a(root_ / "a.mp4", 64, 48, 10.0);
  VideoFile b(root_ / "b.mp4", 64, 48, 10.0);
  a.write(square_frame(64, 48, 0, 0));
  b.write(square_frame(64, 48, 0, 0));
  a = std::move(b);
  a.write(square_frame(64, 48, 1, 1));
  a.close();
  EXPECT_EQ(a.path(), root_ / "b.mp4");
  EXPECT_EQ(count_video_frames(root_ / "b.mp4"), 2);
  EXPECT_FALSE(fs::exists(root_ / "a.mp4"));
  EXPECT_FALSE(fs::exists(partial_of(root_ / "a.mp4")));
}

// A full disk, as the encoder's thread meets it: a file size limit of 64 KiB (in a child
// process, so that the limit stays there) while frames of noise, which hardly compress, go in.
// The error comes back from write() or close(), naming the file; nothing is left behind.
void write_until_the_disk_is_full(const fs::path& file) {
  rlimit limit{64 * 1024, 64 * 1024};
  std::signal(SIGXFSZ, SIG_IGN);  // write() fails with EFBIG instead of killing the process
  if (setrlimit(RLIMIT_FSIZE, &limit) != 0) std::_Exit(3);
  BgrImage noise{320, 240, std::vector<std::uint8_t>(320 * 240 * 3)};
  std::uint32_t x = 12345;
  std::string from_write, from_close;
  {
    VideoFile video(file, 320, 240, 10.0);
    for (int k = 0; k < 200 && from_write.empty(); ++k) {
      for (std::uint8_t& v : noise.pixels) {
        x = x * 1664525u + 1013904223u;
        v = static_cast<std::uint8_t>(x >> 24);
      }
      from_write = error_of([&] { video.write(noise); });
    }
    from_close = error_of([&] { video.close(); });
  }
  std::fprintf(stderr, "write: %s\nclose: %s\n", from_write.c_str(), from_close.c_str());
  const bool named = contains(from_close, file.string()) &&
                     (from_write.empty() || contains(from_write, file.string()));
  const bool said = contains(from_close, "encoder failed at frame");
  const bool gone = !fs::exists(file) && !fs::exists(partial_of(file));
  // _Exit runs no destructor: the child's own temporary folder (its pid's) goes here.
  std::error_code ec;
  fs::remove_all(file.parent_path(), ec);
  std::_Exit(named && said && gone ? 0 : 1);
}

TEST_F(VideoFileTest, EncoderErrorSurfacesNamingFileAndLeavesNothing) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const fs::path file = root_ / "full.mp4";
  EXPECT_EXIT(write_until_the_disk_is_full(file), ::testing::ExitedWithCode(0),
              "close: cannot finish video .*full\\.mp4.*: the encoder failed at frame");
}

TEST_F(VideoFileTest, BadRateOrSizeIsRefusedAtOpening) {
  const fs::path file = root_ / "bad.mp4";
  for (double fps : {0.0, -1.0, 240.5, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    const std::string msg = error_of([&] { VideoFile v(file, 64, 48, fps); });
    EXPECT_TRUE(contains(msg, "fps")) << fps << ": " << msg;
    EXPECT_THROW(VideoFile(file, 64, 48, fps), std::invalid_argument) << fps;
  }
  EXPECT_NO_THROW(VideoFile(file, 64, 48, 240.0));
  // Beyond libx264's 16384 a side, and beyond H.264's largest level (139,264 macroblocks).
  for (const auto& [w, h] : {std::pair{16386, 16}, std::pair{16, 20000}, std::pair{8192, 8192}}) {
    const std::string msg = error_of([&, w = w, h = h] { VideoFile v(file, w, h, 10.0); });
    EXPECT_TRUE(contains(msg, std::to_string(w) + "x" + std::to_string(h))) << msg;
    EXPECT_TRUE(contains(msg, file.string())) << msg;
    EXPECT_THROW(VideoFile(file, w, h, 10.0), std::invalid_argument);
  }
  // MPEG-4 part 2 stops at 8190 a side (FFmpeg's encoder); Motion-JPEG does not.
  EXPECT_THROW(VideoFile(file, 8192, 16, 10.0, "mp4v"), std::invalid_argument);
  EXPECT_THROW(VideoFile(file, 0, 120, 10.0), std::invalid_argument);
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(fs::exists(partial_of(file)));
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
  EXPECT_FALSE(fs::exists(partial_of(root_ / "dir.mp4")));
  EXPECT_THROW(count_video_frames(root_ / "none.mp4"), std::runtime_error);
}

}  // namespace
