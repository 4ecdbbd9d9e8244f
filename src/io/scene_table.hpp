// The scene keys, declared once: path, kind, range, unit, one line of doc, and how the value
// reaches the Scene. The reader, its validation, the writer of the resolved scene.yaml, the
// reference document and `covsim defaults` all come from this table. Private to src/io.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "covsim/io/scene.hpp"

namespace covsim::scene_table {

// Bounds that keep every quantity physical and the arithmetic finite: beyond them a run
// would be nonsense (NaN poses from t = 0) long before it was a study.
inline constexpr double kMaxCoordinate = 1e5;  // m, domain corners, obstacle centres
inline constexpr double kMaxLength = 1e3;      // m, radii, ranges, clearances
inline constexpr double kMaxGain = 1e3;        // k_u, k_omega, gamma, heading gain
inline constexpr double kMaxSpeed = 1e4;       // m/s or rad/s, k_i and limits
inline constexpr double kMaxTime = 1e7;        // s, durations, windows, output times
inline constexpr std::size_t kMaxRobots = 10000;
inline constexpr std::size_t kMaxObstacles = 10000;
inline constexpr std::size_t kMaxHeatmapTimes = 10000;

enum class Kind {
  number,           ///< a real number
  integer,          ///< a whole number
  boolean,          ///< true or false
  choice,           ///< one of `choices`
  angle,            ///< radians under the key, or degrees under `<key>_deg`
  optional_number,  ///< a number, or absent for none
  // Read by explicit code beside the table (defaults or checks that span keys):
  name,            ///< the output folder's name
  seed,            ///< a 64-bit unsigned integer
  point,           ///< [x, y]
  mesh,            ///< a mesh file, relative to the scene file or in the asset path
  derived_number,  ///< a number whose default comes from another key
  derived_angle,   ///< an angle whose default comes from another key
  k_i,             ///< a number, `paper` or `tight` (Value::text names the rule)
  poses,           ///< a list of [x, y, theta]
  placement,       ///< a field of robots.placement (resolved into poses, never written)
  obstacles,       ///< a list of maps obstacles.*
  times,           ///< a list of times
};

/// An interval; open ends exclude the bound.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool open_lo = false;
  bool open_hi = false;
};

/// A value travelling between the YAML text and the Scene.
struct Value {
  double number = 0.0;
  long long integer = 0;
  bool flag = false;
  std::size_t choice = 0;
  std::string text;
  std::optional<double> maybe;
  std::vector<double> numbers;
};

struct Key {
  std::string path;  ///< dotted; `*` stands for a list index (obstacles.*.radius)
  Kind kind;
  Range range;
  const char* unit;
  const char* doc;
  std::vector<const char*> choices;
  Value (*get)(const Scene&) = nullptr;
  void (*set)(Scene&, const Value&) = nullptr;
  const char* default_doc = nullptr;  ///< shown for the default where it is not a plain value
  const char* example = nullptr;      ///< `covsim defaults` text for a key without a default
  bool required = false;
};

const std::vector<Key>& keys();
/// The key at `path`; throws std::logic_error for a path the table lacks (a bug).
const Key& key(const std::string& path);
/// The names allowed in the map at `prefix` ("" for the top level, "obstacles.*" for an element).
std::vector<std::string> children(const std::string& prefix);

}  // namespace covsim::scene_table
