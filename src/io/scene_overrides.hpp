// `--set key.path=value` overrides, applied to the YAML tree before validation. Private to
// src/io (parse_override is public in scene.hpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "covsim/io/scene.hpp"

namespace covsim {

/// Sets the value at the override's path in `root` (creating maps, appending to a list at
/// its end index). Throws SceneError naming `origin`, the override and the reason.
void apply_override(YAML::Node& root, const Override& o, const std::string& origin);

}  // namespace covsim
