// Every check a scene gets before it runs, in one place, for the command line, sweeps and
// Python alike: what the scene file's own fields cannot say alone (the frames the encoder can
// take, perception without rendering, the memory the run needs) and the warnings a run gives
// (a drive too slow for the paper's guarantee, heatmaps asked for after the end).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "covsim/app/resources.hpp"
#include "covsim/io/scene.hpp"

namespace covsim {

/// How the scene is to be run.
struct RunConditions {
  bool render = true;                 ///< false: --no-render (no frames whatever the scene says)
  std::optional<MemoryLimit> memory;  ///< none: the memory is not checked
};

/// Throws SceneError naming the scene file, the key and the reason for a scene that cannot
/// run under `run`; returns every warning for it, the scene file's own first.
std::vector<std::string> validate(const Scene& scene, const RunConditions& run);

/// Refuses frames the encoder cannot take: a robot mosaic larger than 8192 px a side or than
/// H.264's largest frame (level 6.2, 139,264 macroblocks). Nothing is checked when no video is
/// asked for.
void check_frame_outputs(const Scene& scene, bool render);

/// Refuses camera perception without rendering (render.enabled false, or --no-render).
void check_perception(const Scene& scene, bool render);

/// outputs.heatmap_times within the run (at or before time.duration, to a nanosecond), in
/// increasing order: the heatmaps it writes; the others are warned of.
std::vector<double> heatmap_times_within(const Scene& scene);

}  // namespace covsim
