// The renderer's options as a run sets them from its scene: the meshes (the robot's scaled to
// the body radius), the robot camera, the overview's size and the multisampling.
#pragma once

#include <optional>

#include "io/scene.hpp"
#include "render/renderer.hpp"

namespace covsim {

/// Loads the scene's meshes (throws naming a file that will not load); `device` as --device.
RenderOptions render_options(const Scene& s, std::optional<int> device);

}  // namespace covsim
