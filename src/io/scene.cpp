// Scene files: YAML -> overrides -> strict validation -> resolved Scene, and back to YAML.
#include "io/scene.hpp"

#include "io/mesh_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <utility>

namespace covsim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kPlacementAttempts = 100000;  // per robot

// Bounds that keep every quantity physical and the arithmetic finite: beyond them a run
// would be nonsense (NaN poses from t = 0) long before it was a study.
constexpr double kMaxCoordinate = 1e5;    // m, domain corners, poses, obstacle centres
constexpr double kMaxLength = 1e3;        // m, radii, ranges, clearances
constexpr double kMaxGain = 1e3;          // k_u, k_omega, gamma, heading gain
constexpr double kMaxSpeed = 1e4;         // m/s or rad/s, k_i and limits
constexpr double kMaxTime = 1e7;          // s, durations, windows, output times
constexpr double kMaxPoseAngle = 4.0 * kPi;  // rad, |theta| of a given pose
constexpr std::size_t kMaxRobots = 10000;
constexpr std::size_t kMaxObstacles = 10000;
constexpr std::size_t kMaxHeatmapTimes = 10000;
constexpr double kMaxHeatmapPixels = 1e8;
constexpr std::size_t kMaxOverrideNodes = 100000;  // an override value, aliases expanded
constexpr std::uintmax_t kMaxSceneBytes = 4u << 20;
// yaml-cpp spends about 3 us and 500 bytes a node: bounding the separators (every node
// needs a comma or a line of its own) keeps a hostile file to a second and 200 MB.
constexpr std::size_t kMaxSceneSeparators = 200000;

/// Shortest decimal text that reads back to exactly v (locale independent).
std::string fmt(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string join_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

/// What a node is, for "expected X, got Y" messages.
std::string describe(const YAML::Node& n) {
  if (!n.IsDefined()) return "nothing";
  switch (n.Type()) {
    case YAML::NodeType::Null: return "no value";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Scalar:
      return (n.Tag() == "!" ? "the quoted string '" : "'") + n.Scalar() + "'";
    default: return "nothing";
  }
}

/// Builds messages of the form `origin:line: path: reason`.
class Reporter {
 public:
  explicit Reporter(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& path,
                         const std::string& reason) const {
    std::ostringstream os;
    os << origin_;
    const bool marked = at.IsDefined() && !at.Mark().is_null();
    if (marked) os << ':' << at.Mark().line + 1;
    os << ": ";
    if (!path.empty()) os << path << ": ";
    os << reason;
    if (at.IsDefined() && !marked) os << " (set by an override)";
    throw SceneError(os.str());
  }
  [[noreturn]] void fail_line(int line0, const std::string& reason) const {
    std::ostringstream os;
    os << origin_;
    if (line0 >= 0) os << ':' << line0 + 1;
    os << ": " << reason;
    throw SceneError(os.str());
  }
  const std::string& origin() const { return origin_; }

 private:
  std::string origin_;
};

/// A located value: the node (possibly undefined) and its dotted path.
struct Field {
  YAML::Node node;
  std::string path;
  YAML::Node anchor;  ///< where to point when `node` is absent: the enclosing map

  bool present() const { return node.IsDefined(); }
  const YAML::Node& where() const { return present() ? node : anchor; }
};

// ---- scalar readers ---------------------------------------------------------------------

void require_plain_scalar(const Reporter& rep, const Field& f, const char* what) {
  if (!f.node.IsScalar() || f.node.Tag() == "!")
    rep.fail(f.node, f.path, std::string("expected ") + what + ", got " + describe(f.node));
}

double read_number(const Reporter& rep, const Field& f) {
  require_plain_scalar(rep, f, "a number");
  double v = 0.0;
  if (!YAML::convert<double>::decode(f.node, v))
    rep.fail(f.node, f.path, "expected a number, got " + describe(f.node));
  if (!std::isfinite(v))
    rep.fail(f.node, f.path, "must be a finite number, got '" + f.node.Scalar() + "'");
  return v;
}

/// Strict decimal integer (yaml-cpp would read 010 as octal).
long long read_integer(const Reporter& rep, const Field& f) {
  require_plain_scalar(rep, f, "an integer");
  std::string s = f.node.Scalar();
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  long long v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size())
    rep.fail(f.node, f.path, "expected an integer, got " + describe(f.node));
  return v;
}

bool read_bool(const Reporter& rep, const Field& f) {
  require_plain_scalar(rep, f, "true or false");
  bool v = false;
  if (!YAML::convert<bool>::decode(f.node, v))
    rep.fail(f.node, f.path, "expected true or false, got " + describe(f.node));
  return v;
}

std::string read_string(const Reporter& rep, const Field& f) {
  if (!f.node.IsScalar()) rep.fail(f.node, f.path, "expected a string, got " + describe(f.node));
  return f.node.Scalar();
}

/// One of `choices`; returns its index.
std::size_t read_choice(const Reporter& rep, const Field& f,
                        const std::vector<const char*>& choices) {
  const std::string s = read_string(rep, f);
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (s == choices[i]) return i;
    list += (i ? " | " : "") + std::string(choices[i]);
  }
  rep.fail(f.node, f.path, "must be one of " + list + ", got '" + s + "'");
}

void check(const Reporter& rep, bool ok, const Field& f, const std::string& reason) {
  if (!ok) rep.fail(f.where(), f.path, reason);
}

// ---- maps -------------------------------------------------------------------------------

/// A YAML map with a fixed set of allowed keys. An absent optional section reads as empty.
class Map {
 public:
  Map(const Reporter& rep, const Field& f, std::vector<const char*> allowed)
      : rep_(rep), path_(f.path), anchor_(f.where()) {
    if (!f.present()) return;
    if (!f.node.IsMap())
      rep.fail(f.node, f.path, "expected a map, got " + describe(f.node));
    for (auto it = f.node.begin(); it != f.node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) rep.fail(key, f.path, "map keys must be plain names");
      const std::string name = key.Scalar();
      const std::string path = join_path(f.path, name);
      if (std::find_if(allowed.begin(), allowed.end(),
                       [&](const char* a) { return name == a; }) == allowed.end()) {
        std::string list;
        for (std::size_t i = 0; i < allowed.size(); ++i) list += (i ? ", " : "") + std::string(allowed[i]);
        rep.fail(key, path, "unknown key '" + name + "' (allowed here: " + list + ")");
      }
      if (entries_.count(name)) rep.fail(key, path, "duplicate key '" + name + "'");
      entries_.emplace(name, it->second);
    }
  }

  bool has(const std::string& k) const { return entries_.count(k) != 0; }
  Field field(const std::string& k) const {
    auto it = entries_.find(k);
    return {it == entries_.end() ? YAML::Node(YAML::NodeType::Undefined) : it->second,
            join_path(path_, k), anchor_};
  }
  Field required(const std::string& k) const {
    Field f = field(k);
    if (!f.present()) rep_.fail(anchor_, f.path, "missing required field");
    return f;
  }
  Map sub(const std::string& k, std::vector<const char*> allowed) const {
    return Map(rep_, field(k), std::move(allowed));
  }
  Map required_sub(const std::string& k, std::vector<const char*> allowed) const {
    return Map(rep_, required(k), std::move(allowed));
  }

  double number(const std::string& k, double def) const {
    const Field f = field(k);
    return f.present() ? read_number(rep_, f) : def;
  }
  std::optional<double> opt_number(const std::string& k) const {
    const Field f = field(k);
    if (!f.present()) return std::nullopt;
    return read_number(rep_, f);
  }
  double required_number(const std::string& k) const { return read_number(rep_, required(k)); }
  bool boolean(const std::string& k, bool def) const {
    const Field f = field(k);
    return f.present() ? read_bool(rep_, f) : def;
  }
  const std::string& path() const { return path_; }
  const YAML::Node& anchor() const { return anchor_; }

 private:
  const Reporter& rep_;
  std::string path_;
  YAML::Node anchor_;
  std::map<std::string, YAML::Node> entries_;
};

/// `v` in (lo, hi] when `open_low`, else in [lo, hi]; `unit` follows the bound in messages.
void within(const Reporter& rep, const Field& f, double v, double lo, double hi, bool open_low,
            const std::string& unit) {
  const std::string u = unit.empty() ? "" : " " + unit;
  check(rep, open_low ? v > lo : v >= lo, f, std::string("must be ") + (open_low ? "> " : ">= ") + fmt(lo) + u + ", got " + fmt(v));
  check(rep, v <= hi, f, "must be at most " + fmt(hi) + u + ", got " + fmt(v));
}
void within(const Reporter& rep, const Map& m, const std::string& k, double v, double lo, double hi,
            bool open_low, const std::string& unit) {
  within(rep, m.field(k), v, lo, hi, open_low, unit);
}
/// A list of at most `max` entries.
const YAML::Node& bounded_sequence(const Reporter& rep, const Field& f, std::size_t max) {
  if (!f.node.IsSequence()) rep.fail(f.node, f.path, "expected a list, got " + describe(f.node));
  if (f.node.size() > max)
    rep.fail(f.node, f.path, "has " + std::to_string(f.node.size()) + " entries, more than the " +
                                 std::to_string(max) + " allowed");
  return f.node;
}

/// A list of exactly n numbers, e.g. [x, y].
std::vector<double> read_tuple(const Reporter& rep, const Field& f, std::size_t n,
                               const char* shape) {
  if (!f.node.IsSequence() || f.node.size() != n)
    rep.fail(f.node, f.path, std::string("expected ") + shape + ", got " + describe(f.node) +
                                 (f.node.IsSequence() ? " of " + std::to_string(f.node.size()) : ""));
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(read_number(rep, {f.node[i], join_path(f.path, std::to_string(i)), f.node}));
  return out;
}


/// An angle given in radians under `key` or in degrees under `key_deg` (at most one).
std::optional<double> read_angle(const Reporter& rep, const Map& m, const std::string& key) {
  const std::string deg = key + "_deg";
  if (m.has(key) && m.has(deg))
    rep.fail(m.field(deg).node, m.field(deg).path,
             "give either " + m.field(key).path + " or " + m.field(deg).path + ", not both");
  if (m.has(key)) return m.required_number(key);
  if (m.has(deg)) return m.required_number(deg) * kPi / 180.0;
  return std::nullopt;
}
Field angle_field(const Map& m, const std::string& key) {
  return m.has(key + "_deg") ? m.field(key + "_deg") : m.field(key);
}

// ---- placement --------------------------------------------------------------------------

/// Uniform double in [0, 1) from the top 53 bits: portable, unlike uniform_real_distribution.
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::vector<Pose> place_robots(const Reporter& rep, const Field& where, const Placement& pl,
                               std::uint64_t seed, const Domain& d, double body_radius,
                               const std::vector<Obstacle>& obstacles) {
  // Never closer than the overlap and inside-D checks allow, whatever the file says.
  const double margin = std::max(pl.margin, body_radius);
  const double between = std::max(pl.clearance, 2.0 * body_radius);
  const double from_surface = std::max(pl.clearance, body_radius);
  const double w = d.width() - 2.0 * margin;
  const double h = d.height() - 2.0 * margin;
  if (w <= 0.0 || h <= 0.0)
    rep.fail(where.where(), where.path + ".margin",
             "margin " + fmt(margin) + " leaves no room inside the domain");
  // Discs of diameter `between` pack no denser than pi / (2 sqrt 3): more would search for ever.
  const double area = (w + between) * (h + between);
  const double need = pl.count * kPi * 0.25 * between * between;
  if (need > 0.9069 * area)
    rep.fail(where.where(), where.path,
             std::to_string(pl.count) + " robots at least " + fmt(between) + " m apart cannot fit in the " + fmt(w) +
                 " x " + fmt(h) + " m left inside the margin; lower count or clearance (" + fmt(pl.clearance) +
                 ") or margin (" + fmt(pl.margin) + ")");
  std::mt19937_64 rng(seed);
  std::vector<Pose> poses;
  for (int k = 0; k < pl.count; ++k) {
    bool placed = false;
    for (int attempt = 0; attempt < kPlacementAttempts && !placed; ++attempt) {
      Pose p;
      p.x = d.xmin + margin + unit(rng) * w;
      p.y = d.ymin + margin + unit(rng) * h;
      p.theta = kPi - unit(rng) * 2.0 * kPi;  // (-pi, pi]
      const Eigen::Vector2d c = p.position();
      bool ok = true;
      for (const Pose& q : poses)
        if ((c - q.position()).norm() < between) { ok = false; break; }
      for (const Obstacle& o : obstacles)
        if (ok && (c - o.centre).norm() - o.radius < from_surface) { ok = false; break; }
      if (ok) { poses.push_back(p); placed = true; }
    }
    if (!placed)
      rep.fail(where.where(), where.path,
               "could not place robot " + std::to_string(k) + " of " + std::to_string(pl.count) +
                   " after " + std::to_string(kPlacementAttempts) +
                   " attempts; lower count or clearance (" + fmt(pl.clearance) + ") or margin (" +
                   fmt(pl.margin) + ")");
  }
  return poses;
}

// ---- overrides --------------------------------------------------------------------------

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    out.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return out;
}

bool parse_index(const std::string& s, std::size_t& idx) {
  if (s.empty() || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), idx);
  return res.ec == std::errc() && res.ptr == s.data() + s.size();
}

struct TooLarge {};

/// A copy without source marks: the value's own one-line text must not read as a file line.
/// The copy expands aliases, so it is bounded by `budget` nodes (an alias bomb is refused).
YAML::Node unmarked(const YAML::Node& n, std::size_t& budget) {
  if (budget == 0) throw TooLarge{};
  --budget;
  YAML::Node out;
  switch (n.Type()) {
    case YAML::NodeType::Scalar: out = YAML::Node(n.Scalar()); break;
    case YAML::NodeType::Sequence:
      out = YAML::Node(YAML::NodeType::Sequence);
      for (const YAML::Node& e : n) out.push_back(unmarked(e, budget));
      break;
    case YAML::NodeType::Map:
      out = YAML::Node(YAML::NodeType::Map);
      for (auto it = n.begin(); it != n.end(); ++it)
        out.force_insert(unmarked(it->first, budget), unmarked(it->second, budget));
      break;
    default: out = YAML::Node(YAML::NodeType::Null); break;
  }
  out.SetTag(n.Tag());  // keeps quoted scalars ("!") apart from plain ones ("?")
  return out;
}

/// `origin` prefixes the messages when the override is applied to a file (empty: at parse time).
YAML::Node parse_override_value(const Override& o, const std::string& origin) {
  const std::string at = origin.empty() ? "" : origin + ": ";
  std::size_t budget = kMaxOverrideNodes;
  try {
    return unmarked(YAML::Load(o.value), budget);
  } catch (const YAML::Exception& e) {
    throw SceneError(at + "override '" + o.path + "=" + o.value + "': value is not valid YAML: " + e.msg);
  } catch (const TooLarge&) {
    throw SceneError(at + "override '" + o.path + "': the value expands to more than " +
                     std::to_string(kMaxOverrideNodes) + " YAML nodes (aliases included)");
  }
}

void apply_override(YAML::Node& root, const Override& o, const std::string& origin) {
  const std::string what = origin + ": override '" + o.path + "=" + o.value + "'";
  const YAML::Node value = parse_override_value(o, origin);
  const std::vector<std::string> comps = split_path(o.path);
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  YAML::Node cur = root;
  std::string walked;
  for (std::size_t i = 0; i < comps.size(); ++i) {
    const std::string& c = comps[i];
    const bool last = i + 1 == comps.size();
    const std::string here = join_path(walked, c);
    if (cur.IsSequence()) {
      std::size_t idx = 0;
      if (!parse_index(c, idx))
        throw SceneError(what + ": " + walked + " is a list; '" + c + "' is not an index");
      if (idx > cur.size() || (idx == cur.size() && !last))
        throw SceneError(what + ": " + here + ": index out of range (list has " +
                         std::to_string(cur.size()) + " entries)");
      if (last) {
        if (idx == cur.size()) cur.push_back(value);
        else cur[idx] = value;
        return;
      }
      YAML::Node next = cur[idx];
      cur.reset(next);
    } else if (cur.IsMap() || cur.IsNull()) {
      if (last) {
        cur[c] = value;
        return;
      }
      if (!cur[c] || cur[c].IsNull()) cur[c] = YAML::Node(YAML::NodeType::Map);
      YAML::Node next = cur[c];
      cur.reset(next);  // rebinding; operator= would overwrite the parent's entry
    } else {
      throw SceneError(what + ": " + walked + " is a single value, so it has no '" + c + "'");
    }
    walked = here;
  }
}

// ---- the scene --------------------------------------------------------------------------

Scene build_scene(const YAML::Node& root_node, const Reporter& rep, const std::string& origin) {
  Scene s;
  s.source_path = origin;
  const Field root{root_node, "", root_node};
  if (!root_node.IsDefined() || root_node.IsNull())
    rep.fail_line(-1, "the scene is empty; expected a map of settings");
  if (!root_node.IsMap())
    rep.fail(root_node, "", "expected a map of settings at the top level, got " + describe(root_node));
  const Map top(rep, root,
                {"name", "seed", "mode", "world", "domain", "grid", "time", "stop_when_covered",
                 "covered_threshold", "sensing", "coverage", "avoidance", "safety", "supervisor",
                 "limits", "robots", "obstacles", "outputs", "physics", "render"});

  // name: the output folder's name, so keep it to a safe character set.
  if (top.has("name")) {
    const Field f = top.field("name");
    s.name = read_string(rep, f);
    const bool safe = !s.name.empty() && s.name != "." && s.name != ".." &&
                      std::all_of(s.name.begin(), s.name.end(), [](char c) {
                        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' ||
                               c == '-' || c == '.';
                      });
    check(rep, safe, f, "must be a non-empty folder name of letters, digits, '_', '-' and '.', got '" +
                            s.name + "'");
  } else {
    s.name = std::filesystem::path(origin).stem().string();
    if (s.name.empty()) s.name = "scene";
  }
  if (top.has("seed")) {
    const Field f = top.field("seed");
    require_plain_scalar(rep, f, "a non-negative integer");
    std::uint64_t v = 0;
    const std::string& t = f.node.Scalar();
    const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
    check(rep, !t.empty() && res.ec == std::errc() && res.ptr == t.data() + t.size(), f,
          "expected a non-negative integer, got " + describe(f.node));
    s.seed = v;
  }
  if (top.has("mode"))
    s.mode = read_choice(rep, top.field("mode"), {"paper", "safe"}) == 0 ? ControlMode::paper
                                                                       : ControlMode::safe;
  if (top.has("world"))
    s.world = read_choice(rep, top.field("world"), {"bullet", "kinematic"}) == 0 ? WorldKind::bullet
                                                                                 : WorldKind::kinematic;
  {
    const Map m = top.sub("render", {"enabled", "rate", "overview", "robots", "png", "video", "depth",
                                     "tint_ground", "camera", "overview_size", "obstacle_mesh", "codec"});
    RenderSettings& r = s.render;
    r.enabled = m.boolean("enabled", r.enabled);
    r.rate = m.number("rate", r.rate);
    within(rep, m, "rate", r.rate, 0.0, 1e4, true, "frames/s");
    r.overview = m.boolean("overview", r.overview);
    r.robots = m.boolean("robots", r.robots);
    r.png = m.boolean("png", r.png);
    r.video = m.boolean("video", r.video);
    r.depth = m.boolean("depth", r.depth);
    r.tint_ground = m.boolean("tint_ground", r.tint_ground);
    if (m.has("codec")) {
      static const char* const kCodecs[] = {"avc1", "mp4v", "MJPG"};
      r.codec = kCodecs[read_choice(rep, m.field("codec"), {"avc1", "mp4v", "MJPG"})];
    }
    auto pixels = [&](const Map& mm, const char* key, int def) {
      if (!mm.has(key)) return def;
      const Field f = mm.field(key);
      const long long v = read_integer(rep, f);
      check(rep, v >= 16 && v <= 8192, f, "must be an integer in [16, 8192], got " + std::to_string(v));
      return static_cast<int>(v);
    };
    const Map cam = m.sub("camera", {"width", "height", "mount_x", "mount_z", "pitch"});
    r.camera.width = pixels(cam, "width", r.camera.width);
    r.camera.height = pixels(cam, "height", r.camera.height);
    r.camera.mount_x = cam.number("mount_x", r.camera.mount_x);
    within(rep, cam, "mount_x", r.camera.mount_x, -100.0, 100.0, false, "m");
    r.camera.mount_z = cam.number("mount_z", r.camera.mount_z);
    within(rep, cam, "mount_z", r.camera.mount_z, 0.0, 100.0, true, "m");
    r.camera.pitch = cam.number("pitch", r.camera.pitch);
    check(rep, std::abs(r.camera.pitch) < kPi / 2, cam.field("pitch"), "must be in (-pi/2, pi/2), got " + fmt(r.camera.pitch));
    const Map ov = m.sub("overview_size", {"width", "height"});
    r.overview_width = pixels(ov, "width", r.overview_width);
    r.overview_height = pixels(ov, "height", r.overview_height);
    std::filesystem::path mesh = std::filesystem::path(COVSIM_ASSET_DIR) / "cylinder.obj";
    if (m.has("obstacle_mesh")) {
      const std::filesystem::path given = read_string(rep, m.field("obstacle_mesh"));
      mesh = given.is_absolute() ? given : std::filesystem::path(origin).parent_path() / given;
    }
    r.obstacle_mesh = std::filesystem::absolute(mesh).lexically_normal().string();
    if (r.enabled) {
      try {
        load_mesh(r.obstacle_mesh);
      } catch (const AssetError& e) {
        rep.fail(m.has("obstacle_mesh") ? m.field("obstacle_mesh").node : m.anchor(),
                 join_path(m.path(), "obstacle_mesh"), e.what());
      }
    }
  }
  {
    const Map m = top.sub("physics", {"substep_hz", "walls", "wall_height"});
    s.physics.substep_hz = m.number("substep_hz", s.physics.substep_hz);
    // The upper bound is per step (at most 10000 substeps), checked once time.dt is known.
    within(rep, m, "substep_hz", s.physics.substep_hz, 0.0, std::numeric_limits<double>::max(), true, "Hz");
    s.physics.walls = m.boolean("walls", s.physics.walls);
    s.physics.wall_height = m.number("wall_height", s.physics.wall_height);
    // The rear rays run at half the lowest obstacle or wall: it must reach the robots' hulls.
    within(rep, m, "wall_height", s.physics.wall_height, 0.05, kMaxLength, false, "m");
  }

  // Domain.
  {
    const Map m = top.required_sub("domain", {"min", "max"});
    const auto lo = read_tuple(rep, m.required("min"), 2, "[x, y]");
    const auto hi = read_tuple(rep, m.required("max"), 2, "[x, y]");
    for (const auto& [key, v] : {std::pair<const char*, const std::vector<double>*>{"min", &lo}, {"max", &hi}})
      for (std::size_t i = 0; i < 2; ++i)
        within(rep, Field{m.field(key).node[i], join_path(m.field(key).path, std::to_string(i)), m.field(key).node},
               (*v)[i], -kMaxCoordinate, kMaxCoordinate, false, "m");
    check(rep, hi[0] > lo[0] && hi[1] > lo[1], m.field("max"),
          "must exceed domain.min in both coordinates, got min [" + fmt(lo[0]) + ", " + fmt(lo[1]) +
              "] and max [" + fmt(hi[0]) + ", " + fmt(hi[1]) + "]");
    s.domain = Domain{lo[0], lo[1], hi[0], hi[1]};
  }
  {
    const Map m = top.required_sub("grid", {"resolution"});
    s.grid_resolution = m.required_number("resolution");
    within(rep, m, "resolution", s.grid_resolution, 0.0, std::min(s.domain.width(), s.domain.height()), true, "m");
    const double h = s.grid_resolution;
    for (const auto& [side, len] : {std::pair<const char*, double>{"width", s.domain.width()},
                                    std::pair<const char*, double>{"height", s.domain.height()}}) {
      const double n = std::round(len / h);
      // Cell indices are ints; the memory check bounds the total long before this.
      check(rep, n <= 1e8, m.field("resolution"),
            std::string("gives ") + fmt(n) + " cells along the domain " + side + ", more than 1e8");
      check(rep, n >= 1.0 && std::abs(len - n * h) <= 1e-6 * h, m.field("resolution"),
            std::string("the domain ") + side + " " + fmt(len) + " is not a multiple of " + fmt(h));
    }
  }
  {
    const Map m = top.required_sub("time", {"dt", "duration"});
    s.dt = m.required_number("dt");
    s.duration = m.required_number("duration");
    within(rep, m, "dt", s.dt, 0.0, kMaxTime, true, "s");
    within(rep, m, "duration", s.duration, 0.0, std::numeric_limits<double>::max(), true, "s");
    check(rep, s.dt <= s.duration, m.field("dt"),
          "must not exceed time.duration (" + fmt(s.duration) + "), got " + fmt(s.dt));
    // A run takes duration / dt steps exactly: no overshoot, no silent rounding.
    const double steps = s.duration / s.dt;
    check(rep, steps <= 1e9, m.field("duration"),
          "is " + fmt(steps) + " steps of time.dt = " + fmt(s.dt) + ", more than 1e9");
    check(rep, std::abs(steps - std::round(steps)) <= 1e-6 * std::max(1.0, steps), m.field("duration"),
          "must be a whole number of time.dt = " + fmt(s.dt) + " steps, got " + fmt(s.duration));
    within(rep, m, "dt", s.dt, 0.0, 1.0, true, "s");
    within(rep, m, "duration", s.duration, 0.0, kMaxTime, true, "s");
  }
  // Cross-checks against the time step, once both sections are read.
  {
    const Map r = top.sub("render", {"enabled", "rate", "overview", "robots", "png", "video", "depth",
                                     "tint_ground", "camera", "overview_size", "obstacle_mesh", "codec"});
    check(rep, s.render.rate * s.dt <= 1.0 + 1e-9, r.field("rate"),
          "must not exceed one frame a step, 1 / time.dt = " + fmt(1.0 / s.dt) + ", got " + fmt(s.render.rate));
    const Map p = top.sub("physics", {"substep_hz", "walls", "wall_height"});
    check(rep, s.physics.substep_hz * s.dt <= 10000.0, p.field("substep_hz"),
          "asks for more than 10000 substeps a step (time.dt = " + fmt(s.dt) + "), got " + fmt(s.physics.substep_hz));
  }
  s.stop_when_covered = top.boolean("stop_when_covered", s.stop_when_covered);
  s.covered_threshold = top.number("covered_threshold", s.covered_threshold);
  check(rep, s.covered_threshold > 0.0 && s.covered_threshold < 1.0, top.field("covered_threshold"),
        "must be in (0, 1), got " + fmt(s.covered_threshold));

  // Sensing.
  {
    const Map m = top.sub("sensing", {"range", "half_angle", "half_angle_deg"});
    s.sensing.R = m.number("range", s.sensing.R);
    within(rep, m, "range", s.sensing.R, 0.0, kMaxLength, true, "m");
    if (auto a = read_angle(rep, m, "half_angle")) s.sensing.alpha = *a;
    check(rep, s.sensing.alpha > 0.0 && s.sensing.alpha < kPi / 2.0, angle_field(m, "half_angle"),
          m.has("half_angle_deg")
              ? "must be in (0, 90) degrees, got " + fmt(m.required_number("half_angle_deg"))
              : "must be in (0, pi/2) radians, got " + fmt(s.sensing.alpha));
  }
  {
    const Map m = top.sub("coverage", {"c_star", "k_u", "k_omega", "map"});
    s.coverage.c_star = m.number("c_star", s.coverage.c_star);
    s.coverage.k_u = m.number("k_u", s.coverage.k_u);
    s.coverage.k_omega = m.number("k_omega", s.coverage.k_omega);
    within(rep, m, "c_star", s.coverage.c_star, 0.0, 1e4, true, "");
    within(rep, m, "k_u", s.coverage.k_u, 0.0, kMaxGain, true, "");
    within(rep, m, "k_omega", s.coverage.k_omega, 0.0, kMaxGain, true, "");
    if (m.has("map"))
      s.law_map = read_choice(rep, m.field("map"), {"own", "global"}) == 0 ? LawMap::own
                                                                           : LawMap::global;
  }
  {
    const Map m = top.sub("avoidance",
                          {"r", "detection_radius", "beta", "beta_deg", "k_i", "k_i_margin"});
    AvoidanceParams& a = s.avoidance;
    a.alpha = s.sensing.alpha;
    a.r = m.number("r", a.r);
    within(rep, m, "r", a.r, 0.0, kMaxLength, true, "m");
    a.R_d = m.number("detection_radius", s.sensing.R);
    check(rep, a.R_d > a.r, m.field("detection_radius"),
          "must exceed avoidance.r (" + fmt(a.r) + "), got " + fmt(a.R_d) +
              (m.has("detection_radius") ? "" : " (defaulted to sensing.range)"));
    within(rep, m, "detection_radius", a.R_d, 0.0, kMaxLength, true, "m");
    a.beta = s.sensing.alpha / 2.0;
    if (auto b = read_angle(rep, m, "beta")) a.beta = *b;
    check(rep, a.beta > 0.0 && a.beta < a.alpha, angle_field(m, "beta"),
          m.has("beta_deg")
              ? "must be in (0, sensing half-angle " + fmt(a.alpha * 180.0 / kPi) + ") degrees, got " +
                    fmt(m.required_number("beta_deg"))
              : "must be in (0, sensing half-angle " + fmt(a.alpha) + ") radians, got " + fmt(a.beta));
    s.k_i_margin = m.number("k_i_margin", s.k_i_margin);
    within(rep, m, "k_i_margin", s.k_i_margin, 0.0, 100.0, true, "");
    const Field ki = m.field("k_i");
    if (ki.present() && !(ki.node.IsScalar() && ki.node.Scalar() == "auto")) {
      double v = 0.0;
      if (!ki.node.IsScalar() || ki.node.Tag() == "!" || !YAML::convert<double>::decode(ki.node, v))
        rep.fail(ki.node, ki.path, "expected a number or 'auto', got " + describe(ki.node));
      a.k_i = read_number(rep, ki);
      within(rep, m, "k_i", a.k_i, 0.0, kMaxSpeed, true, "m/s");
    } else {
      a.k_i = s.k_i_margin * backing_speed_bound(s.coverage.k_u, s.sensing.alpha,
                                                 s.coverage.c_star, s.sensing.R);
      check(rep, a.k_i <= kMaxSpeed, ki,
            "auto (k_i_margin x bound (27a) from coverage.k_u, coverage.c_star, sensing.range and "
            "sensing.half_angle) gives " + fmt(a.k_i) + " m/s, more than " + fmt(kMaxSpeed) +
                " m/s; lower those or give k_i as a number");
    }
  }
  {
    const Map m = top.sub("safety", {"margin", "gamma"});
    s.safety.r = s.avoidance.r;
    s.safety.margin = m.number("margin", s.safety.margin);
    s.safety.gamma = m.number("gamma", s.safety.gamma);
    within(rep, m, "margin", s.safety.margin, 0.0, kMaxLength, false, "m");
    within(rep, m, "gamma", s.safety.gamma, 0.0, kMaxGain, true, "1/s");
  }
  {
    const Map m = top.sub("supervisor",
                          {"enabled", "stall_rate", "window", "obstacle_clearance",
                           "waypoint_separation", "arrive_tolerance", "cruise_speed",
                           "heading_gain", "turn_rate", "give_up_progress", "give_up_time",
                           "min_region_area"});
    SupervisorParams& p = s.supervisor;
    p.enabled = m.boolean("enabled", p.enabled);
    p.stall_rate = m.number("stall_rate", p.stall_rate);
    within(rep, m, "stall_rate", p.stall_rate, 0.0, kMaxGain, false, "1/s");
    struct Bound {
      const char* key;
      double* value;
      double max;
      const char* unit;
    };
    const Bound pos[] = {{"window", &p.window, kMaxTime, "s"},
                         {"obstacle_clearance", &p.obstacle_clearance, kMaxLength, "m"},
                         {"waypoint_separation", &p.waypoint_separation, kMaxLength, "m"},
                         {"arrive_tolerance", &p.arrive_tolerance, kMaxLength, "m"},
                         {"cruise_speed", &p.cruise_speed, kMaxSpeed, "m/s"},
                         {"heading_gain", &p.heading_gain, kMaxGain, "1/s"},
                         {"turn_rate", &p.turn_rate, kMaxSpeed, "rad/s"},
                         {"give_up_progress", &p.give_up_progress, kMaxLength, "m"},
                         {"give_up_time", &p.give_up_time, kMaxTime, "s"},
                         {"min_region_area", &p.min_region_area, kMaxCoordinate * kMaxCoordinate, "m^2"}};
    for (const Bound& b : pos) {
      *b.value = m.number(b.key, *b.value);
      within(rep, m, b.key, *b.value, 0.0, b.max, true, b.unit);
    }
  }
  {
    const Map m = top.sub("limits", {"u_max", "omega_max"});
    s.limits.u_max = m.opt_number("u_max");
    s.limits.omega_max = m.opt_number("omega_max");
    if (s.limits.u_max) within(rep, m, "u_max", *s.limits.u_max, 0.0, kMaxSpeed, true, "m/s");
    if (s.limits.omega_max) within(rep, m, "omega_max", *s.limits.omega_max, 0.0, kMaxSpeed, true, "rad/s");
  }

  // Obstacles (before robots: placement and overlap checks need them).
  if (top.has("obstacles")) {
    const Field f = top.field("obstacles");
    const YAML::Node& seq = bounded_sequence(rep, f, kMaxObstacles);
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const Map m(rep, {seq[i], join_path(f.path, std::to_string(i)), seq},
                  {"centre", "radius", "height"});
      Obstacle o;
      const auto c = read_tuple(rep, m.required("centre"), 2, "[x, y]");
      o.centre = Eigen::Vector2d(c[0], c[1]);
      o.radius = m.required_number("radius");
      within(rep, m, "radius", o.radius, 0.0, kMaxLength, true, "m");
      o.height = m.number("height", o.height);
      // The rear rays run at half the lowest obstacle or wall: it must reach the robots' hulls.
      within(rep, m, "height", o.height, 0.05, kMaxLength, false, "m");
      // Nearest point of D to the centre: an obstacle that misses D changes nothing but cost.
      const double nx = std::clamp(o.centre.x(), s.domain.xmin, s.domain.xmax);
      const double ny = std::clamp(o.centre.y(), s.domain.ymin, s.domain.ymax);
      check(rep, std::hypot(o.centre.x() - nx, o.centre.y() - ny) < o.radius, m.field("centre"),
            "obstacle at (" + fmt(o.centre.x()) + ", " + fmt(o.centre.y()) + ") with radius " + fmt(o.radius) +
                " lies wholly outside the domain");
      s.obstacles.push_back(o);
    }
  }

  // Robots.
  {
    const Map m = top.required_sub("robots", {"body_radius", "rear_rays", "poses", "placement", "mesh",
                                              "mass", "friction"});
    s.body_radius = m.number("body_radius", s.body_radius);
    within(rep, m, "body_radius", s.body_radius, 0.0, kMaxLength, true, "m");
    s.robot_mass = m.number("mass", s.robot_mass);
    within(rep, m, "mass", s.robot_mass, 0.0, 1e6, true, "kg");
    s.robot_friction = m.number("friction", s.robot_friction);
    within(rep, m, "friction", s.robot_friction, 0.0, 100.0, false, "");
    // A mesh path is relative to the scene file's folder; the default is the shipped robot.
    std::filesystem::path mesh = std::filesystem::path(COVSIM_ASSET_DIR) / "robot.obj";
    if (m.has("mesh")) {
      const std::filesystem::path given = read_string(rep, m.field("mesh"));
      mesh = given.is_absolute() ? given : std::filesystem::path(origin).parent_path() / given;
    }
    // Absolute, so that the resolved scene.yaml reads back from any folder.
    s.robot_mesh = std::filesystem::absolute(mesh).lexically_normal().string();
    try {
      require_solid(load_mesh(s.robot_mesh), s.robot_mesh);
    } catch (const AssetError& e) {
      if (m.has("mesh")) rep.fail(m.field("mesh").node, m.field("mesh").path, e.what());
      rep.fail(m.anchor(), join_path(m.path(), "mesh"), std::string("the default robot mesh: ") + e.what());
    }
    if (m.has("rear_rays")) {
      const Field f = m.field("rear_rays");
      const long long n = read_integer(rep, f);
      check(rep, n >= 2 && n <= 1024, f, "must be an integer in [2, 1024], got " + std::to_string(n));
      s.rear_rays = static_cast<int>(n);
    }
    if (m.has("poses") && m.has("placement"))
      rep.fail(m.field("placement").node, m.field("placement").path,
               "give either robots.poses or robots.placement, not both");
    if (!m.has("poses") && !m.has("placement"))
      rep.fail(m.anchor(), m.path(), "missing robots.poses or robots.placement (give exactly one)");
    const double br = s.body_radius;
    std::vector<Field> where;  // per robot, for the checks below
    if (m.has("poses")) {
      const Field f = m.field("poses");
      const YAML::Node& seq = bounded_sequence(rep, f, kMaxRobots);
      check(rep, seq.size() > 0, f, "the robot list is empty; give at least one pose");
      for (std::size_t i = 0; i < seq.size(); ++i) {
        const Field pf{seq[i], join_path(f.path, std::to_string(i)), seq};
        const auto v = read_tuple(rep, pf, 3, "[x, y, theta]");
        within(rep, Field{pf.node[2], join_path(pf.path, "2"), pf.node}, v[2], -kMaxPoseAngle, kMaxPoseAngle,
               false, "rad (theta)");
        s.robots.push_back(Pose{v[0], v[1], v[2]});
        where.push_back(pf);
      }
    } else {
      const Map p = m.sub("placement", {"count", "clearance", "margin"});
      Placement pl;
      const Field cf = p.required("count");
      const long long n = read_integer(rep, cf);
      check(rep, n >= 1 && n <= static_cast<long long>(kMaxRobots), cf,
            "must be an integer in [1, " + std::to_string(kMaxRobots) +
                "] (the robot list is empty otherwise), got " + std::to_string(n));
      pl.count = static_cast<int>(n);
      pl.clearance = p.number("clearance", pl.clearance);
      within(rep, p, "clearance", pl.clearance, 0.0, kMaxLength, false, "m");
      pl.margin = p.number("margin", pl.margin);
      within(rep, p, "margin", pl.margin, 0.0, kMaxLength, false, "m");
      s.robots = place_robots(rep, m.field("placement"), pl, s.seed, s.domain, br, s.obstacles);
      s.placement = pl;
      where.assign(s.robots.size(), m.field("placement"));
    }
    const Domain& d = s.domain;
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      const Pose& q = s.robots[i];
      const std::string at = "robot " + std::to_string(i) + " at (" + fmt(q.x) + ", " + fmt(q.y) + ")";
      check(rep, q.x - d.xmin >= br && d.xmax - q.x >= br && q.y - d.ymin >= br && d.ymax - q.y >= br,
            where[i], at + " is not at least body_radius " + fmt(br) + " inside the domain");
      for (std::size_t j = 0; j < i; ++j) {
        const double dist = (q.position() - s.robots[j].position()).norm();
        check(rep, dist >= 2.0 * br, where[i],
              at + " overlaps robot " + std::to_string(j) + ": centre distance " + fmt(dist) +
                  " < 2 * body_radius = " + fmt(2.0 * br));
      }
      for (std::size_t j = 0; j < s.obstacles.size(); ++j) {
        const Obstacle& o = s.obstacles[j];
        const double dist = (q.position() - o.centre).norm();
        check(rep, dist >= o.radius + br, where[i],
              at + " overlaps obstacle " + std::to_string(j) + ": distance from its centre " +
                  fmt(dist) + " < radius + body_radius = " + fmt(o.radius + br));
      }
    }
  }

  // Outputs.
  {
    const Map m = top.sub("outputs", {"record_every", "heatmap_times", "robot_heatmaps", "plots",
                                      "pixels_per_metre"});
    Outputs& o = s.outputs;
    o.record_every = m.number("record_every", o.record_every);
    within(rep, m, "record_every", o.record_every, 0.0, kMaxTime, true, "s");
    if (m.has("heatmap_times")) {
      const Field f = m.field("heatmap_times");
      const YAML::Node& seq = bounded_sequence(rep, f, kMaxHeatmapTimes);
      for (std::size_t i = 0; i < seq.size(); ++i) {
        const Field tf{seq[i], join_path(f.path, std::to_string(i)), seq};
        const double t = read_number(rep, tf);
        within(rep, tf, t, 0.0, kMaxTime, false, "s");
        o.heatmap_times.push_back(t);
      }
    }
    o.robot_heatmaps = m.boolean("robot_heatmaps", o.robot_heatmaps);
    o.plots = m.boolean("plots", o.plots);
    const Field ppm = m.field("pixels_per_metre");
    if (ppm.present()) {
      const long long n = read_integer(rep, ppm);
      check(rep, n >= 1 && n <= 10000, ppm, "must be an integer in [1, 10000], got " + std::to_string(n));
      o.heatmap_pixels_per_metre = static_cast<int>(n);
    }
    // Checked with the default too: a large domain at the default scale is as big.
    const double scale = o.heatmap_pixels_per_metre;
    const double pixels = s.domain.width() * s.domain.height() * scale * scale;
    check(rep, pixels <= kMaxHeatmapPixels, ppm,
          "makes heatmaps of " + fmt(pixels) + " pixels for this " + fmt(s.domain.width()) + " x " +
              fmt(s.domain.height()) + " m domain at " + fmt(scale) + " pixels a metre" +
              (ppm.present() ? "" : " (the default)") + ", more than 1e8; lower outputs.pixels_per_metre");
  }
  return s;
}

// ---- emitting ---------------------------------------------------------------------------

YAML::Emitter& num(YAML::Emitter& out, double v) { return out << fmt(v); }

void emit_pair(YAML::Emitter& out, double a, double b) {
  out << YAML::Flow << YAML::BeginSeq;
  num(out, a);
  num(out, b);
  out << YAML::EndSeq;
}

}  // namespace

Override parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  const auto malformed = [&](const std::string& why) {
    return SceneError("malformed override '" + text + "': " + why +
                      " (expected key.path=value, e.g. sensing.range=5)");
  };
  if (eq == std::string::npos) throw malformed("no '='");
  Override o;
  o.path = text.substr(0, eq);
  o.value = text.substr(eq + 1);
  const auto trim = [](std::string& s) {
    const char* ws = " \t";
    const std::size_t b = s.find_first_not_of(ws);
    s = b == std::string::npos ? std::string() : s.substr(b, s.find_last_not_of(ws) - b + 1);
  };
  trim(o.path);
  if (o.path.empty()) throw malformed("empty key path");
  for (const std::string& c : split_path(o.path)) {
    if (c.empty()) throw malformed("empty component in key path '" + o.path + "'");
    if (c.find_first_of(" \t") != std::string::npos)
      throw malformed("whitespace in key path '" + o.path + "'");
  }
  std::string v = o.value;
  trim(v);
  if (v.empty()) throw malformed("empty value");
  parse_override_value(o, "");  // syntax check now, applied later
  return o;
}

Scene load_scene_text(const std::string& yaml, const std::string& origin,
                      const std::vector<Override>& overrides) {
  const Reporter rep(origin);
  const auto separators = static_cast<std::size_t>(
      std::count_if(yaml.begin(), yaml.end(), [](char c) { return c == ',' || c == '\n'; }));
  if (separators > kMaxSceneSeparators)
    rep.fail_line(-1, "the scene has " + std::to_string(separators) + " list entries and lines, more than " +
                          std::to_string(kMaxSceneSeparators) + "; a scene file holds settings, not data");
  YAML::Node root;
  try {
    const std::vector<YAML::Node> docs = YAML::LoadAll(yaml);
    if (docs.size() > 1)
      rep.fail(docs[1], "", "the file holds " + std::to_string(docs.size()) +
                                " YAML documents; a scene is one document (remove the '---' separators)");
    if (!docs.empty()) root = docs[0];
  } catch (const YAML::ParserException& e) {
    rep.fail_line(e.mark.is_null() ? -1 : e.mark.line, "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    rep.fail_line(-1, std::string("cannot read YAML: ") + e.what());
  }
  try {
    if (!overrides.empty() && root.IsDefined() && !root.IsNull() && !root.IsMap())
      rep.fail(root, "", "expected a map of settings at the top level, got " + describe(root));
    for (const Override& o : overrides) apply_override(root, o, origin);
    return build_scene(root, rep, origin);
  } catch (const YAML::Exception& e) {  // a yaml-cpp surprise, still reported as ours
    rep.fail_line(e.mark.is_null() ? -1 : e.mark.line, std::string("invalid scene: ") + e.what());
  }
}

Scene load_scene(const std::string& path, const std::vector<Override>& overrides) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (st.type() == std::filesystem::file_type::not_found)
    throw SceneError(path + ": cannot open scene file: " + std::strerror(ENOENT));
  if (st.type() == std::filesystem::file_type::directory)
    throw SceneError(path + ": cannot read scene file: " + std::strerror(EISDIR));
  if (!ec && st.type() != std::filesystem::file_type::regular)
    throw SceneError(path + ": cannot read scene file: not a regular file (a device, pipe or socket)");
  if (!ec) {
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec && size > kMaxSceneBytes)
      throw SceneError(path + ": cannot read scene file: " + std::to_string(size) + " bytes, more than the " +
                       std::to_string(kMaxSceneBytes) + " a scene file may have");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw SceneError(path + ": cannot open scene file: " + std::strerror(err ? err : ENOENT));
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) {
    const int err = errno;
    throw SceneError(path + ": cannot read scene file: " + std::strerror(err ? err : EIO));
  }
  return load_scene_text(buf.str(), path, overrides);
}

std::string scene_to_yaml(const Scene& s) {
  YAML::Emitter out;
  out.SetIndent(2);
  out << YAML::Comment("covsim resolved scene (from " + s.source_path +
                       "): every default filled, poses explicit, k_i numeric");
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << s.name;
  out << YAML::Key << "seed" << YAML::Value << s.seed;
  out << YAML::Key << "mode" << YAML::Value << (s.mode == ControlMode::paper ? "paper" : "safe");
  out << YAML::Key << "world" << YAML::Value << (s.world == WorldKind::bullet ? "bullet" : "kinematic");
  {
    const RenderSettings& r = s.render;
    out << YAML::Key << "render" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "enabled" << YAML::Value << r.enabled;
    out << YAML::Key << "rate" << YAML::Value;
    num(out, r.rate);
    out << YAML::Key << "overview" << YAML::Value << r.overview;
    out << YAML::Key << "robots" << YAML::Value << r.robots;
    out << YAML::Key << "png" << YAML::Value << r.png;
    out << YAML::Key << "video" << YAML::Value << r.video;
    out << YAML::Key << "depth" << YAML::Value << r.depth;
    out << YAML::Key << "tint_ground" << YAML::Value << r.tint_ground;
    out << YAML::Key << "codec" << YAML::Value << r.codec;
    out << YAML::Key << "camera" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "width" << YAML::Value << r.camera.width;
    out << YAML::Key << "height" << YAML::Value << r.camera.height;
    out << YAML::Key << "mount_x" << YAML::Value;
    num(out, r.camera.mount_x);
    out << YAML::Key << "mount_z" << YAML::Value;
    num(out, r.camera.mount_z);
    out << YAML::Key << "pitch" << YAML::Value;
    num(out, r.camera.pitch);
    out << YAML::EndMap;
    out << YAML::Key << "overview_size" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "width" << YAML::Value << r.overview_width;
    out << YAML::Key << "height" << YAML::Value << r.overview_height;
    out << YAML::EndMap;
    out << YAML::Key << "obstacle_mesh" << YAML::Value << r.obstacle_mesh;
    out << YAML::EndMap;
  }
  out << YAML::Key << "physics" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "substep_hz" << YAML::Value;
  num(out, s.physics.substep_hz);
  out << YAML::Key << "walls" << YAML::Value << s.physics.walls;
  out << YAML::Key << "wall_height" << YAML::Value;
  num(out, s.physics.wall_height);
  out << YAML::EndMap;

  out << YAML::Key << "domain" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "min" << YAML::Value;
  emit_pair(out, s.domain.xmin, s.domain.ymin);
  out << YAML::Key << "max" << YAML::Value;
  emit_pair(out, s.domain.xmax, s.domain.ymax);
  out << YAML::EndMap;

  out << YAML::Key << "grid" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "resolution" << YAML::Value;
  num(out, s.grid_resolution) << YAML::EndMap;
  out << YAML::Key << "time" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "dt" << YAML::Value;
  num(out, s.dt) << YAML::Key << "duration" << YAML::Value;
  num(out, s.duration) << YAML::EndMap;
  out << YAML::Key << "stop_when_covered" << YAML::Value << s.stop_when_covered;
  out << YAML::Key << "covered_threshold" << YAML::Value;
  num(out, s.covered_threshold);

  // A block map of number entries.
  const auto numbers = [&out](const char* section,
                              std::initializer_list<std::pair<const char*, double>> kv) {
    out << YAML::Key << section << YAML::Value << YAML::BeginMap;
    for (const auto& [k, v] : kv) {
      out << YAML::Key << k << YAML::Value;
      num(out, v);
    }
  };
  numbers("sensing", {{"range", s.sensing.R}, {"half_angle", s.sensing.alpha}});
  out << YAML::EndMap;
  numbers("coverage", {{"c_star", s.coverage.c_star}, {"k_u", s.coverage.k_u},
                       {"k_omega", s.coverage.k_omega}});
  out << YAML::Key << "map" << YAML::Value << (s.law_map == LawMap::own ? "own" : "global");
  out << YAML::EndMap;
  numbers("avoidance", {{"r", s.avoidance.r}, {"detection_radius", s.avoidance.R_d},
                        {"beta", s.avoidance.beta}, {"k_i", s.avoidance.k_i},
                        {"k_i_margin", s.k_i_margin}});
  out << YAML::EndMap;
  numbers("safety", {{"margin", s.safety.margin}, {"gamma", s.safety.gamma}});
  out << YAML::EndMap;

  const SupervisorParams& p = s.supervisor;
  out << YAML::Key << "supervisor" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "enabled" << YAML::Value << p.enabled;
  for (const auto& [k, v] : {std::pair<const char*, double>{"stall_rate", p.stall_rate},
                             {"window", p.window},
                             {"obstacle_clearance", p.obstacle_clearance},
                             {"waypoint_separation", p.waypoint_separation},
                             {"arrive_tolerance", p.arrive_tolerance},
                             {"cruise_speed", p.cruise_speed},
                             {"heading_gain", p.heading_gain},
                             {"turn_rate", p.turn_rate},
                             {"give_up_progress", p.give_up_progress},
                             {"give_up_time", p.give_up_time},
                             {"min_region_area", p.min_region_area}}) {
    out << YAML::Key << k << YAML::Value;
    num(out, v);
  }
  out << YAML::EndMap;

  if (s.limits.u_max || s.limits.omega_max) {
    out << YAML::Key << "limits" << YAML::Value << YAML::BeginMap;
    if (s.limits.u_max) {
      out << YAML::Key << "u_max" << YAML::Value;
      num(out, *s.limits.u_max);
    }
    if (s.limits.omega_max) {
      out << YAML::Key << "omega_max" << YAML::Value;
      num(out, *s.limits.omega_max);
    }
    out << YAML::EndMap;
  }

  out << YAML::Key << "robots" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "body_radius" << YAML::Value;
  num(out, s.body_radius);
  out << YAML::Key << "rear_rays" << YAML::Value << s.rear_rays;
  out << YAML::Key << "mesh" << YAML::Value << s.robot_mesh;
  out << YAML::Key << "mass" << YAML::Value;
  num(out, s.robot_mass);
  out << YAML::Key << "friction" << YAML::Value;
  num(out, s.robot_friction);
  out << YAML::Key << "poses";
  if (s.placement)
    out << YAML::Comment("placed from seed " + std::to_string(s.seed) + ": count " +
                         std::to_string(s.placement->count) + ", clearance " +
                         fmt(s.placement->clearance) + ", margin " + fmt(s.placement->margin));
  out << YAML::Value << YAML::BeginSeq;
  for (const Pose& q : s.robots) {
    out << YAML::Flow << YAML::BeginSeq;
    num(out, q.x);
    num(out, q.y);
    num(out, q.theta);
    out << YAML::EndSeq;
  }
  out << YAML::EndSeq << YAML::EndMap;

  out << YAML::Key << "obstacles" << YAML::Value;
  if (s.obstacles.empty()) out << YAML::Flow;
  out << YAML::BeginSeq;
  for (const Obstacle& o : s.obstacles) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "centre" << YAML::Value;
    emit_pair(out, o.centre.x(), o.centre.y());
    out << YAML::Key << "radius" << YAML::Value;
    num(out, o.radius) << YAML::Key << "height" << YAML::Value;
    num(out, o.height) << YAML::EndMap;
  }
  out << YAML::EndSeq;

  const Outputs& o = s.outputs;
  out << YAML::Key << "outputs" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "record_every" << YAML::Value;
  num(out, o.record_every);
  out << YAML::Key << "heatmap_times" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double t : o.heatmap_times) num(out, t);
  out << YAML::EndSeq;
  out << YAML::Key << "robot_heatmaps" << YAML::Value << o.robot_heatmaps;
  out << YAML::Key << "plots" << YAML::Value << o.plots;
  out << YAML::Key << "pixels_per_metre" << YAML::Value << o.heatmap_pixels_per_metre;
  out << YAML::EndMap;

  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::string scene_hash(const Scene& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  std::istringstream in(scene_to_yaml(s));
  for (std::string line; std::getline(in, line);) {
    // The resolver's comments hold no setting (a value may contain '#', but not after a blank).
    if (line.rfind('#', 0) == 0) line.clear();
    const std::size_t comment = line.find(" #");
    if (comment != std::string::npos) line.erase(comment);
    for (const char c : line + "\n") {
      h ^= static_cast<unsigned char>(c);
      h *= 0x100000001b3ULL;
    }
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace covsim
