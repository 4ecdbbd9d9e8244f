#include "covsim/io/assets.hpp"

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <sstream>
#include <system_error>

namespace fs = std::filesystem;

namespace covsim {

namespace {

struct AddedFolders {
  std::mutex mutex;
  std::vector<fs::path> folders;
};

// A function's static: add_asset_folder runs from other files' static initialisers.
AddedFolders& added_folders() {
  static AddedFolders added;
  return added;
}

}  // namespace

void add_asset_folder(const fs::path& dir) {
  AddedFolders& added = added_folders();
  const std::lock_guard<std::mutex> lock(added.mutex);
  if (std::find(added.folders.begin(), added.folders.end(), dir) == added.folders.end()) {
    added.folders.push_back(dir);
  }
}

std::vector<fs::path> asset_search_path() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("COVSIM_ASSET_PATH"); env != nullptr) {
    std::stringstream list(env);
    for (std::string dir; std::getline(list, dir, ':');) {
      if (!dir.empty()) candidates.emplace_back(dir);
    }
  }
  {
    AddedFolders& added = added_folders();
    const std::lock_guard<std::mutex> lock(added.mutex);
    candidates.insert(candidates.end(), added.folders.begin(), added.folders.end());
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    // build/<preset>/covsim and build/<preset>/tests/*: the build copies assets/ to
    // build/<preset>/assets; <prefix>/bin/covsim: the install puts them in <prefix>/share.
    fs::path dir = exe.parent_path();
    for (int up = 0; up < 3 && !dir.empty(); ++up, dir = dir.parent_path()) {
      candidates.push_back(dir / "assets");
      candidates.push_back(dir / "share" / "covsim" / "assets");
    }
  }
  std::vector<fs::path> out;
  for (const fs::path& c : candidates) {
    if (fs::is_directory(c, ec)) out.push_back(fs::absolute(c, ec).lexically_normal());
  }
  return out;
}

std::optional<fs::path> find_asset(const std::string& name) {
  std::error_code ec;
  for (const fs::path& dir : asset_search_path()) {
    if (fs::exists(dir / name, ec)) return dir / name;
  }
  return std::nullopt;
}

std::optional<std::string> asset_name(const fs::path& file) {
  const fs::path f = file.lexically_normal();
  for (const fs::path& dir : asset_search_path()) {
    const fs::path rel = f.lexically_relative(dir);
    if (!rel.empty() && *rel.begin() != ".." && rel.is_relative() &&
        find_asset(rel.string()) == f) {
      return rel.string();
    }
  }
  return std::nullopt;
}

}  // namespace covsim
