// Video output: MP4 (or AVI fallback) videos through libavcodec, plain frames in (png.hpp
// writes the PNG sequences, frame_panels.hpp lays out mosaics); libav stays inside video.cpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "covsim/core/image.hpp"

namespace covsim {

/// A video file, encoded through libavcodec on a thread of its own. The constructor tries, in
/// order, H.264 'avc1' (libx264) in .mp4, 'mp4v' (MPEG-4 part 2) in .mp4, then 'MJPG' in .avi:
/// the file's extension is set to the container's (.mp4 or .avi) whatever `file` had, and
/// path() gives the final name. An MP4 has its index (the moov box) at the front, so that it
/// plays while it downloads. MP4 needs an even width and height: an odd one is padded by one
/// black column on the right / row at the bottom (the frames passed to write() keep the size
/// given here; encoded_width/height() tell the file's).
///
/// The file is written as path() + ".partial" and renamed to path() by close() once it is
/// finished and verified: a file under the final name is always whole. On an error, or when
/// the object goes without close(), the partial file is removed.
class VideoFile {
 public:
  /// Creates the parent folders of `file` and opens it at `fps` frames per second (fractional
  /// rates are kept exactly to 1/65535). Throws std::invalid_argument naming fps when it is not
  /// in (0, 240], on a non-positive size, or on a size larger than `first_choice` can encode
  /// (H.264: 16384 a side and 139,264 macroblocks, its largest level 6.2; mp4v: 8190 a side;
  /// MJPG: 65535), naming the file and the size; std::runtime_error naming the file and each
  /// codec tried when none opens. `first_choice` ("avc1" = H.264, "mp4v" or "MJPG") is tried
  /// first, then the others in that order; std::invalid_argument for another name.
  VideoFile(std::filesystem::path file, int width, int height, double fps,
            const std::string& first_choice = "avc1");
  /// Without close(): stops the encoder, drops the frames still queued and removes the partial
  /// file (never throws).
  ~VideoFile();
  VideoFile(const VideoFile&) = delete;
  VideoFile& operator=(const VideoFile&) = delete;
  VideoFile(VideoFile&&) noexcept;
  VideoFile& operator=(VideoFile&&) noexcept;

  /// Copies the frame into the encoder's queue and returns; it waits only while the queue is
  /// full (at most 8 frames, 64 MiB). Throws std::runtime_error naming the file when the
  /// frame's size or buffer length does not match the video's, when the file is closed, or
  /// when the encoder failed on an earlier frame (saying on which and why); a frame that
  /// throws is not counted.
  void write(const BgrImage& frame);

  /// Waits for the queued frames to be encoded, finishes the file, re-opens it for reading to
  /// check that it opens and holds the frames written, then renames it to path(). A frame
  /// count off by more than one, or a different frame size, is reported through warning(); an
  /// encoder error, or a file that cannot be re-opened, throws std::runtime_error naming it
  /// (and the file is removed). Nothing is checked when no frame was written. A second call is
  /// a no-op.
  void close();

  /// Frames accepted by write() so far (all of them encoded once close() returns).
  std::int64_t frames() const;
  /// The file, with its final extension.
  const std::filesystem::path& path() const;
  /// The FourCC in use: "avc1", "mp4v" or "MJPG".
  std::string codec() const;
  /// The libavcodec encoder writing the file: "libx264", "mpeg4" or "mjpeg".
  std::string backend() const;
  int width() const;
  int height() const;
  /// The size stored in the file (width/height rounded up to even for MP4).
  int encoded_width() const;
  int encoded_height() const;
  double fps() const;
  /// Empty when the first codec opened and close() found nothing amiss; otherwise what
  /// happened ("avc1 in .mp4 failed (...); using mp4v", a frame count mismatch...),
  /// "; "-separated.
  const std::string& warning() const;
  bool closed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The number of frames in a video, counted by decoding them all (not the container's
/// estimate). Throws std::runtime_error naming the file when it cannot be opened.
std::int64_t count_video_frames(const std::filesystem::path& file);

}  // namespace covsim
