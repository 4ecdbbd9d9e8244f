// Where covsim's own assets (the robot and cylinder meshes) are found: a search path that
// works from the build tree, from an install prefix and from COVSIM_ASSET_PATH, so that no
// file names a folder of the machine it was built on.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace covsim {

/// COVSIM_ASSET_PATH (folders separated by ':'), then `assets/` beside or above the running
/// executable (the build tree), then `../share/covsim/assets` above it (an install prefix).
/// Only folders that exist are listed.
std::vector<std::filesystem::path> asset_search_path();

/// The first `<folder>/<name>` of the search path that exists.
std::optional<std::filesystem::path> find_asset(const std::string& name);

/// `file` as a name relative to the asset folder that holds it, when one of the search path
/// does; nullopt otherwise.
std::optional<std::string> asset_name(const std::filesystem::path& file);

}  // namespace covsim
