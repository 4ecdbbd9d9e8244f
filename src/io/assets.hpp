// Where covsim's own assets (the robot and cylinder meshes) are found: a search path that
// works from the build tree, from an install prefix and from COVSIM_ASSET_PATH, so that no
// file names a folder of the machine it was built on.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace covsim {

/// COVSIM_ASSET_PATH (folders separated by ':'), then the folders given to add_asset_folder
/// (a program built against an installed covsim: find_package(covsim) adds its
/// `<prefix>/share/covsim/assets`), then `assets/` beside or above the running executable (the
/// build tree), then `../share/covsim/assets` above it (an install prefix). Only folders that
/// exist are listed.
std::vector<std::filesystem::path> asset_search_path();

/// Adds `dir` to the search path, after COVSIM_ASSET_PATH and before the folders found from the
/// executable. The package config of an install compiles a call of it into every program that
/// links covsim::io, so that the program finds the installed assets from anywhere.
void add_asset_folder(const std::filesystem::path& dir);

/// The first `<folder>/<name>` of the search path that exists.
std::optional<std::filesystem::path> find_asset(const std::string& name);

/// `file` as a name relative to the asset folder that holds it, when one of the search path
/// does; nullopt otherwise.
std::optional<std::string> asset_name(const std::filesystem::path& file);

}  // namespace covsim
