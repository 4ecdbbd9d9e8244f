// The renderer's options as a run sets them from its scene: the meshes (the robot's scaled to
// the body radius), the robot camera, the overview's size and the multisampling.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "covsim/io/scene.hpp"
#include "covsim/render/renderer.hpp"

namespace covsim {

/// A colour per robot, distinct for the first ten (the tab10 palette), cycling after: every
/// picture of a run colours robot i so.
Eigen::Vector3f robot_colour(std::size_t i);

/// The colour (RGB in [0, 1]) the overview shows the scene's obstacles in, for the pictures
/// that draw them flat: the top of render.obstacle_mesh, which the overview sees from straight
/// above and lights at its albedo; the renderer's built-in cylinder's when the file will not
/// load (rendering off), white for a mesh without colours (as the renderer draws it).
Eigen::Vector3f obstacle_colour(const Scene& scene);

/// The scene at one instant as the renderer draws it: D, the obstacles, the sensing cone,
/// every robot at `poses` in robot_colour, the waypoints that are set. No ground maps: who
/// draws them sets them.
RenderScene render_scene(const Scene& scene, const std::vector<Pose>& poses,
                         const std::vector<std::optional<Eigen::Vector2d>>& waypoints = {});

/// Loads the scene's meshes (throws naming a file that will not load); `device` as --device.
RenderOptions render_options(const Scene& s, std::optional<int> device);

/// What a run renders with: `frames` (render.* on) and the camera perception share one
/// renderer, so one EGL context and one upload of the meshes serve both. The perception alone
/// gets a single-sampled one: it never reads colour. Null when neither needs one. Throws
/// RenderError with what was tried when EGL cannot start.
std::shared_ptr<Renderer> open_renderer(const Scene& s, bool frames, std::optional<int> device);

}  // namespace covsim
