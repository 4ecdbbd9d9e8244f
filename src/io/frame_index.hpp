// frames/index.csv: which file holds each robot camera's frame, with the time and the robot's
// pose when it was taken, so that a vision user pairs images with ground truth without
// parsing file names. Rows are appended to a temporary sibling, renamed to index.csv at
// close(): an index.csv that exists is complete.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "covsim/core/geometry.hpp"
#include "covsim/io/run_log.hpp"

namespace covsim {

inline constexpr char kFrameIndexHeader[] = "frame,t,robot,x,y,theta,file,depth";

/// One robot camera's frame.
struct FrameIndexRow {
  std::int64_t frame = 0;  ///< capture number from 0: the PNGs' number and the video's frame
  double t = 0.0;          ///< s, simulated
  int robot = 0;           ///< 0 .. N-1
  Pose pose;               ///< the robot's pose at t: m, m, rad
  std::string file;        ///< the colour frame, relative to the index's folder (frames/)
  std::string depth;       ///< the depth PNG, relative to frames/; empty without depth
};

/// kFrameIndexHeader's columns: t as format_time, the pose lossless (format_double), files as
/// given (no commas).
std::string format_frame_index_row(const FrameIndexRow& r);

/// The colour frame's `file`: "robot_<i>/<frame, 6 digits>.png" when PNG sequences are
/// written; otherwise "../video/robots.mp4", whose frame number `frame` shows robot i in tile
/// i of the mosaic (left to right, then top to bottom); empty when neither is written.
std::string robot_frame_file(std::size_t robot, std::int64_t frame, bool png, bool video);

/// The depth PNG's `depth`: "robot_<i>_depth/<frame, 6 digits>.png".
std::string robot_depth_file(std::size_t robot, std::int64_t frame);

/// The index, written row by row to `.<name>.partial` beside `file` and renamed to `file` by
/// close(). Every failure throws std::runtime_error naming the file. Destroyed without
/// close(), it removes the partial file and leaves no index.
class FrameIndex {
 public:
  /// Creates the folder of `file` and opens the partial file with the header.
  explicit FrameIndex(std::filesystem::path file);
  ~FrameIndex();
  FrameIndex(const FrameIndex&) = delete;
  FrameIndex& operator=(const FrameIndex&) = delete;

  /// Appends `r`; std::invalid_argument when its file or depth holds a comma or a line break.
  void row(const FrameIndexRow& r);
  /// Flushes, closes and renames the partial file to file(); a second call is a no-op.
  void close();
  const std::filesystem::path& file() const { return file_; }
  std::size_t rows() const { return rows_; }

 private:
  std::filesystem::path file_;
  std::filesystem::path partial_;
  std::optional<CsvLog> log_;
  std::size_t rows_ = 0;
};

}  // namespace covsim
