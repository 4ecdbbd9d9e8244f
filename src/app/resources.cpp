#include "covsim/app/resources.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

#include "covsim/app/command_line.hpp"
#include "covsim/core/coverage_map.hpp"
#include "covsim/core/robot_profile.hpp"

namespace covsim {

namespace {

// Cells an agent's own map can hold at the end of the run: all of D's, or fewer when a top
// speed v bounds the path (length v T) that the robot drives. The path spans at most v T in x
// and in y, and the footprint reaches R beyond it, so the map holds at most that many metres
// of rows, each a span of whole blocks that widens by less than a block at either end.
double own_map_cells(const Scene& s, double nx, double ny) {
  double speed = s.profile.ideal ? std::numeric_limits<double>::infinity() : max_speed(s.profile);
  if (s.limits.u_max) speed = std::min(speed, *s.limits.u_max);
  if (!std::isfinite(speed)) return nx * ny;
  const double reach = std::ceil((speed * s.duration + 2.0 * s.sensing.R) / s.grid_resolution) + 1;
  return std::min(ny, reach) * std::min(nx, reach + 2.0 * CoverageMap::kBlock);
}

}  // namespace

MemoryEstimate estimate_memory(const Scene& s, bool render) {
  MemoryEstimate m;
  const double nx = std::round(s.domain.width() / s.grid_resolution);
  const double ny = std::round(s.domain.height() / s.grid_resolution);
  const double cells = nx * ny;
  const double robots = static_cast<double>(s.robots.size());
  // float Q; the mask and the supervisor search's cell states a byte each; the cells that
  // search touched and its flood's stack (an index a cell at worst). Each Q_i: a float a cell it
  // can reach, and a row's vector and first column (32 bytes) for each row of D.
  m.maps = cells * (4.0 + 2.0 + 8.0) + robots * (own_map_cells(s, nx, ny) * 4.0 + ny * 32.0);
  const double ppm = s.outputs.heatmap_pixels_per_metre;
  const double pixels = s.domain.width() * s.domain.height() * ppm * ppm;
  // Cell raster (level and colour), the canvas and its resized copy, and the PNG encoder's;
  // a robot's heatmap first copies its tiled map dense.
  m.heatmaps = cells * (s.outputs.robot_heatmaps ? 8.0 : 4.0) + pixels * 3.0 * 3.0;
  if (render && s.render.enabled) {
    const double cam = static_cast<double>(s.render.camera.width) * s.render.camera.height;
    const double over = static_cast<double>(s.render.overview_width) * s.render.overview_height;
    // Colour (3) and depth (4) read-back per camera, the mosaic, a few frames queued per
    // encoder, and the coverage map uploaded as a texture (4 bytes a cell).
    m.frames = (s.render.robots ? robots * cam * 7.0 * 4.0 : 0.0) +
               (s.render.overview ? over * 3.0 * 8.0 : 0.0) + cells * 4.0;
  }
  const double obstacles = static_cast<double>(s.obstacles.size());
  // Pair keys (8 bytes) only for the bodies within r or touching a robot: discs of the body
  // radius pack at most (r / body_radius + 1)^2 of them round it. Neighbour lists hold every
  // robot and obstacle within R_d + 1 of a robot, as many more (a Neighbour is 64 bytes).
  const double near =
      std::pow(std::max(s.avoidance.R_d + 1.0, s.avoidance.r) / s.profile.body_radius + 1.0, 2.0);
  m.pairs = robots * near * (2.0 * 8.0 + 64.0) + robots * (1024.0 + 64.0 * s.rear_rays) +
            obstacles * 32.0;
  return m;
}

std::uint64_t default_memory_limit() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return std::uint64_t{4} << 30;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) / 2;
}

std::optional<std::uint64_t> parse_size(const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  std::string unit = text.substr(used);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  double scale = 1.0;
  if (unit.empty() || unit == "B") {
    scale = 1.0;
  } else if (unit == "K" || unit == "KB" || unit == "KIB") {
    scale = 1024.0;
  } else if (unit == "M" || unit == "MB" || unit == "MIB") {
    scale = 1024.0 * 1024.0;
  } else if (unit == "G" || unit == "GB" || unit == "GIB") {
    scale = 1024.0 * 1024.0 * 1024.0;
  } else if (unit == "T" || unit == "TB" || unit == "TIB") {
    scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  } else {
    return std::nullopt;
  }
  const double bytes = v * scale;
  if (!std::isfinite(bytes) || bytes < 1.0 || bytes > 1.8e19) return std::nullopt;
  return static_cast<std::uint64_t>(bytes);
}

MemoryLimit memory_limit(const std::string& size, const std::string& source) {
  if (size.empty()) return {default_memory_limit(), "half of physical memory"};
  const std::optional<std::uint64_t> bytes = parse_size(size);
  if (!bytes)
    throw UsageError((source.rfind("--", 0) == 0 ? "option " : "") + source + ": '" + size +
                     "' is not a size (e.g. 4G, 512M or a number of bytes)");
  return {*bytes, source};
}

std::string format_bytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000.0 && u < 6) {
    bytes /= 1000.0;
    ++u;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, bytes < 10.0 && u > 0 ? "%.1f %s" : "%.0f %s", bytes, units[u]);
  return buf;
}

void check_memory(const Scene& s, bool render, std::uint64_t limit,
                  const std::string& limit_source) {
  const MemoryEstimate m = estimate_memory(s, render);
  if (m.total() <= static_cast<double>(limit)) return;
  const double cells = std::round(s.domain.width() / s.grid_resolution) *
                       std::round(s.domain.height() / s.grid_resolution);
  char cells_text[64];
  std::snprintf(cells_text, sizeof cells_text, cells < 1e12 ? "%.0f" : "%.3g", cells);
  throw SceneError(
      s.source_path + ": the run would need about " + format_bytes(m.total()) + " (maps " +
      format_bytes(m.maps) + " for " + std::to_string(s.robots.size()) + " robots x " + cells_text +
      " cells of grid.resolution over domain, heatmaps " + format_bytes(m.heatmaps) +
      " from outputs.pixels_per_metre, frames " + format_bytes(m.frames) +
      " from render.*), more than " + "the limit of " + format_bytes(static_cast<double>(limit)) +
      " (" + limit_source +
      "); coarsen grid.resolution, shrink the domain, or raise the limit with --max-memory");
}

}  // namespace covsim
