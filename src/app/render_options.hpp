// The renderer's options as a run sets them from its scene: the meshes (the robot's scaled to
// the body radius), the robot camera, the overview's size and the multisampling.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>

#include "io/scene.hpp"
#include "render/renderer.hpp"

namespace covsim {

/// A colour per robot, distinct for the first ten (the tab10 palette), cycling after: every
/// picture of a run colours robot i so.
Eigen::Vector3f robot_colour(std::size_t i);

/// Loads the scene's meshes (throws naming a file that will not load); `device` as --device.
RenderOptions render_options(const Scene& s, std::optional<int> device);

}  // namespace covsim
