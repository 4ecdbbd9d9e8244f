// Camera frames of a run: the overview and every robot's forward camera, rendered off screen
// at the scene's frame rate and written as PNG sequences and/or videos.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "covsim/app/step_record.hpp"
#include "covsim/io/run_log.hpp"
#include "covsim/io/scene.hpp"

namespace covsim {

class Renderer;

class FrameRecorder {
 public:
  /// Renders on `renderer` (open_renderer's with frames; not null) and opens the outputs
  /// under dir.
  FrameRecorder(const Scene& scene, const std::filesystem::path& dir,
                std::shared_ptr<Renderer> renderer);
  ~FrameRecorder();
  FrameRecorder(const FrameRecorder&) = delete;
  FrameRecorder& operator=(const FrameRecorder&) = delete;

  /// Renders and writes one frame of every stream when the simulation has reached the next
  /// frame time; returns whether it did.
  bool maybe_capture(const StepRecord& rec);
  /// Closes the videos and checks that they reopen with the frames written.
  void close();
  /// "<EGL device>, GL_RENDERER <renderer>", for the log at start.
  std::string device_line() const;
  /// render.* of summary.json: device, GL_RENDERER, frames per stream, video codec, warnings.
  JsonObject summary() const;
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  void capture(const StepRecord& rec);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> warnings_;
};

}  // namespace covsim
