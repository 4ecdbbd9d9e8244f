// What a run will need, checked before anything is allocated: a scene whose maps or images
// would not fit is bad input (exit 2 with the estimate), never an out-of-memory kill.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "covsim/io/scene.hpp"

namespace covsim {

/// Bytes a run of the scene holds at its peak, by what holds them.
struct MemoryEstimate {
  double maps = 0.0;      ///< Q_i per robot, the global map, the mask and the supervisor's marks
  double heatmaps = 0.0;  ///< one heatmap image and its cell raster
  double frames = 0.0;    ///< camera and overview images, read-back buffers, encoder queues
  double pairs = 0.0;     ///< per-pair and per-robot bookkeeping
  double total() const { return maps + heatmaps + frames + pairs; }
};

MemoryEstimate estimate_memory(const Scene& scene, bool render);

/// Half of physical memory: a run leaves room for the system and a second run.
std::uint64_t default_memory_limit();

/// The variable that holds a run's memory limit when --max-memory is not given: read by
/// `covsim run` (the option's fallback) and by `covsim sweep`, whose runs inherit it.
inline constexpr const char* kMaxMemoryEnv = "COVSIM_MAX_MEMORY";

/// A run's memory limit and what set it, for check_memory's message.
struct MemoryLimit {
  std::uint64_t bytes = 0;
  std::string source;
};

/// The limit `size` that `source` (--max-memory, COVSIM_MAX_MEMORY) gave, or half of physical
/// memory when `size` is empty. A `size` that is not one throws UsageError naming the source
/// and the value: a mistyped limit is refused, never replaced by the default.
MemoryLimit memory_limit(const std::string& size, const std::string& source);

/// Parses a size such as `4G`, `512M`, `2.5GiB` or `1000000` (bytes); nullopt when it is not one.
std::optional<std::uint64_t> parse_size(const std::string& text);

/// `bytes` as people write it: `3.2 GB`, `801 MB`, `12 kB`.
std::string format_bytes(double bytes);

/// Throws SceneError naming the scene file, the fields that drive the estimate, the estimate and
/// the limit when the run would need more than `limit` bytes.
void check_memory(const Scene& scene, bool render, std::uint64_t limit,
                  const std::string& limit_source);

}  // namespace covsim
