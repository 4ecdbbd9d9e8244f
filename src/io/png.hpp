// PNG output: numbered PNG sequences of colour frames and 16-bit depth PNGs, each file written
// whole; OpenCV's codecs stay inside png.cpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "covsim/core/image.hpp"

namespace covsim {

/// Empty when `f` is a well-formed frame of `w` x `h` (any size when w == 0), else why not:
/// what the PNG sequences and the videos refuse.
std::string frame_problem(const BgrImage& f, int w, int h);

/// A numbered PNG sequence dir/000000.png, dir/000001.png, ... Each file is written whole
/// (through a temporary sibling and a rename).
class PngSequence {
 public:
  /// Creates `dir` (and its parents); throws std::runtime_error naming it when it cannot.
  explicit PngSequence(std::filesystem::path dir);

  /// Writes the next frame. Throws std::runtime_error naming the file when the frame is empty,
  /// does not hold width * height * 3 bytes, its size differs from the first frame's, or the
  /// file cannot be encoded or written; a frame that throws is not counted.
  void write(const BgrImage& frame);

  /// Frames written so far.
  std::int64_t frames() const { return frames_; }
  const std::filesystem::path& dir() const { return dir_; }
  /// The file frame `index` goes to: dir/%06d.png.
  std::filesystem::path file(std::int64_t index) const;

 private:
  std::filesystem::path dir_;
  int width_ = 0;
  int height_ = 0;
  std::int64_t frames_ = 0;
};

/// Writes `file` as a 16-bit single-channel PNG of depth in millimetres, rounded to nearest:
/// 0 means nothing (depth <= 0, NaN or infinite), values above 65.535 m clamp to 65535.
/// Throws std::invalid_argument on an empty image or one whose pixels do not match its size,
/// std::runtime_error naming the file when it cannot be written.
void write_depth_png(const std::filesystem::path& file, const DepthImage& depth);

/// Reads a 16-bit single-channel PNG (as written by write_depth_png); throws std::runtime_error
/// naming the file when it cannot or when the image is not 16-bit single-channel.
DepthMmImage read_depth_png(const std::filesystem::path& file);

}  // namespace covsim
