// A whole run of a scene with its outputs: CSV logs, heatmaps, plots and summary.json,
// written into a staged folder that appears under its final name only when complete.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "io/scene.hpp"

namespace covsim {

struct RunOptions {
  std::filesystem::path out_dir;  ///< the run's folder; default output/<scene name>
  int threads = 1;
  bool quiet = false;
  bool render = true;         ///< false: --no-render, no frames whatever the scene says
  std::optional<int> device;  ///< EGL device index (--device)
};

/// Runs the scene to its duration (or until covered, if the scene asks) and writes every
/// output; throws on any failure, leaving no folder under out_dir's name.
void run_scene(const Scene& scene, const RunOptions& opt);

}  // namespace covsim
