// Scene files: YAML -> overrides -> validation against the key table -> resolved Scene.
// Plain keys are read by their kind from the table; the code below the generic reader holds
// what spans keys (derived defaults, cross-checks, placement, lists).
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "covsim/core/placement.hpp"
#include "covsim/io/assets.hpp"
#include "covsim/io/mesh_loader.hpp"
#include "covsim/io/scene.hpp"
#include "covsim/io/scene_overrides.hpp"
#include "covsim/io/scene_table.hpp"
#include "covsim/io/yaml_fields.hpp"

namespace covsim {
namespace {

using namespace yaml_fields;
using namespace scene_table;
namespace fs = std::filesystem;

constexpr double kMaxHeatmapPixels = 1e8;
constexpr std::uintmax_t kMaxSceneBytes = 4u << 20;
// yaml-cpp spends about 3 us and 500 bytes a node: bounding the separators (every node
// needs a comma or a line of its own) keeps a hostile file to a second and 200 MB.
constexpr std::size_t kMaxSceneSeparators = 200000;

// ---- structure --------------------------------------------------------------------------

/// Whether some key lies below `path` (so that its value must be a map).
bool has_children(const std::string& path) {
  const std::string head = path + ".";
  return std::any_of(keys().begin(), keys().end(),
                     [&](const Key& k) { return k.path.compare(0, head.size(), head) == 0; });
}

/// Every map is checked against the table: unknown and duplicate keys are errors.
void validate(const Reporter& rep, const Field& f, const std::string& table_path) {
  const std::vector<std::string> names = children(table_path);
  const Map m(rep, f, names);
  for (const std::string& name : names) {
    const Field child = m.field(name);
    const std::string sub = table_path.empty() ? name : table_path + "." + name;
    if (!child.present() || !has_children(sub)) continue;
    if (has_children(sub + ".*")) {
      const YAML::Node& seq = bounded_sequence(rep, child, kMaxObstacles);
      for (std::size_t i = 0; i < seq.size(); ++i) {
        validate(rep, {seq[i], join_path(child.path, std::to_string(i)), seq}, sub + ".*");
      }
    } else {
      validate(rep, child, sub);
    }
  }
}

/// The field at a dotted path below `root`; absent fields point at their nearest map.
Field at(const Field& root, const std::string& path) {
  YAML::Node cur = root.node;
  YAML::Node anchor = root.where();
  std::string walked = root.path;
  std::stringstream parts(path);
  for (std::string c; std::getline(parts, c, '.');) {
    walked = join_path(walked, c);
    if (!cur.IsDefined() || !cur.IsMap()) {
      return {YAML::Node(YAML::NodeType::Undefined), join_path(root.path, path), anchor};
    }
    anchor.reset(cur);  // rebinding; operator= would overwrite the node it refers to
    const YAML::Node& parent = cur;
    const YAML::Node next = parent[c];
    // A missing key gives an invalid node that may not be rebound: stop here.
    if (!next.IsDefined())
      return {YAML::Node(YAML::NodeType::Undefined), join_path(root.path, path), anchor};
    cur.reset(next);
  }
  return {cur, walked, anchor};
}

// ---- ranges -----------------------------------------------------------------------------

/// pi/2 reads better than 1.5707963267948966 in a message.
std::string angle_text(double rad) {
  if (rad == 0.0) return "0";
  if (std::abs(rad - kPi / 2) < 1e-12) return "pi/2";
  if (std::abs(rad + kPi / 2) < 1e-12) return "-pi/2";
  return fmt(rad);
}

std::string degrees_text(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", rad * 180.0 / kPi);
  return buf;
}

/// A multiple of pi/4 as people write it ("pi/2", "4 pi"), or empty: 12.566370614359172 alone
/// does not say which bound it is.
std::string pi_multiple(double rad) {
  const double quarters = rad / (kPi / 4);
  const double n = std::round(quarters);
  if (n == 0.0 || std::abs(n) > 64.0 || std::abs(quarters - n) > 1e-12 * std::abs(n)) return "";
  long num = std::abs(static_cast<long>(n));
  long den = 4;
  while (num % 2 == 0 && den > 1) {
    num /= 2;
    den /= 2;
  }
  return std::string(n < 0 ? "-" : "") + (num == 1 ? "" : std::to_string(num) + " ") + "pi" +
         (den == 1 ? "" : "/" + std::to_string(den));
}

/// `unit` stands in for the key's own where that describes a tuple (robots.poses: "m, m, rad")
/// and the value checked is one of its entries.
void check_range(const Reporter& rep, const Field& f, double v, const Key& k,
                 const char* unit = nullptr) {
  const Range& r = k.range;
  const std::string unit_name = unit != nullptr ? unit : k.unit;
  const std::string u = unit_name.empty() ? "" : " " + unit_name;
  const bool radians = unit_name == "rad";
  const auto in_pi = [&](double b) {
    const std::string p = radians ? pi_multiple(b) : "";
    return p.empty() ? std::string() : " (" + p + ")";
  };
  const bool lo_ok = r.open_lo ? v > r.lo : v >= r.lo;
  const bool hi_ok = r.open_hi ? v < r.hi : v <= r.hi;
  if (lo_ok && hi_ok) return;
  if (k.kind == Kind::integer || k.kind == Kind::placement) {
    rep.fail(f.where(), f.path,
             "must be an integer in [" + fmt(r.lo) + ", " + fmt(r.hi) + "], got " + fmt(v));
  }
  if (r.open_lo && r.open_hi) {
    const std::string lo_pi = radians ? pi_multiple(r.lo) : "";
    const std::string hi_pi = radians ? pi_multiple(r.hi) : "";
    const std::string both =
        lo_pi.empty() || hi_pi.empty() ? "" : " (" + lo_pi + ", " + hi_pi + ")";
    rep.fail(f.where(), f.path,
             "must be in (" + fmt(r.lo) + ", " + fmt(r.hi) + ")" + u + both + ", got " + fmt(v));
  }
  if (!lo_ok)
    rep.fail(f.where(), f.path,
             std::string("must be ") + (r.open_lo ? "> " : ">= ") + fmt(r.lo) + u + in_pi(r.lo) +
                 ", got " + fmt(v));
  rep.fail(f.where(), f.path,
           std::string("must be ") + (r.open_hi ? "< " : "at most ") + fmt(r.hi) + u + in_pi(r.hi) +
               ", got " + fmt(v));
}

/// An angle under `path` in radians or `path_deg` in degrees (at most one), checked against
/// (lo, hi) in the unit it was given in.
std::optional<double> read_angle(const Reporter& rep, const Field& root, const Key& k, double lo,
                                 double hi, const std::string& bound_name = "") {
  const Field rad = at(root, k.path);
  const Field deg = at(root, k.path + "_deg");
  if (rad.present() && deg.present())
    rep.fail(deg.node, deg.path, "give either " + rad.path + " or " + deg.path + ", not both");
  if (!rad.present() && !deg.present()) return std::nullopt;
  const Field& f = rad.present() ? rad : deg;
  const double given = read_number(rep, f);
  const bool in_degrees = !rad.present();
  const double v = in_degrees ? given * kPi / 180.0 : given;
  if (!(v > lo && v < hi)) {
    const auto bound = [&](double b) { return in_degrees ? degrees_text(b) : angle_text(b); };
    const std::string hi_text = bound_name.empty() ? bound(hi) : bound_name + " " + bound(hi);
    rep.fail(f.node, f.path,
             "must be in (" + bound(lo) + ", " + hi_text + ") " +
                 (in_degrees ? "degrees" : "radians") + ", got " + fmt(given));
  }
  return v;
}

// ---- plain keys -------------------------------------------------------------------------

void read_plain_key(const Reporter& rep, const Field& root, const Key& k, Scene& s) {
  if (k.kind == Kind::angle) {
    if (auto a = read_angle(rep, root, k, k.range.lo, k.range.hi)) {
      Value v;
      v.number = *a;
      k.set(s, v);
    }
    return;
  }
  const Field f = at(root, k.path);
  if (!f.present()) {
    if (k.required) rep.fail(f.where(), f.path, "missing required field");
    return;
  }
  Value v;
  switch (k.kind) {
    case Kind::number:
      v.number = read_number(rep, f);
      check_range(rep, f, v.number, k);
      break;
    case Kind::optional_number:
      v.maybe = read_number(rep, f);
      check_range(rep, f, *v.maybe, k);
      break;
    case Kind::integer:
      v.integer = read_integer(rep, f);
      check_range(rep, f, static_cast<double>(v.integer), k);
      break;
    case Kind::boolean:
      v.flag = read_bool(rep, f);
      break;
    case Kind::choice:
      v.choice = read_choice(rep, f, k.choices);
      break;
    default:
      return;
  }
  k.set(s, v);
}

bool is_plain(Kind kind) {
  return kind == Kind::number || kind == Kind::integer || kind == Kind::boolean ||
         kind == Kind::choice || kind == Kind::angle || kind == Kind::optional_number;
}

// ---- keys that span others --------------------------------------------------------------

void read_name_and_seed(const Reporter& rep, const Field& root, const std::string& origin,
                        Scene& s) {
  const Field name = at(root, "name");
  if (name.present()) {
    s.name = read_string(rep, name);
    const bool safe =
        !s.name.empty() && s.name != "." && s.name != ".." &&
        std::all_of(s.name.begin(), s.name.end(), [](char c) {
          return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
        });
    check(rep, safe, name,
          "must be a non-empty folder name of letters, digits, '_', '-' and '.', got '" + s.name +
              "'");
  } else {
    s.name = fs::path(origin).stem().string();
    if (s.name.empty()) s.name = "scene";
  }
  const Field seed = at(root, "seed");
  if (seed.present()) {
    require_plain_scalar(rep, seed, "a non-negative integer");
    const std::string& t = seed.node.Scalar();
    const auto res = std::from_chars(t.data(), t.data() + t.size(), s.seed);
    check(rep, !t.empty() && res.ec == std::errc() && res.ptr == t.data() + t.size(), seed,
          "expected a non-negative integer, got " + describe(seed.node));
  }
}

/// A mesh named relative to the scene file's folder, or found in the asset path: its absolute
/// file and, with `load`, the mesh, loaded now so that a bad one is named with the field that
/// named it.
std::pair<std::string, std::shared_ptr<const TriangleMesh>> read_mesh(const Reporter& rep,
                                                                      const Field& root,
                                                                      const Key& k,
                                                                      const std::string& origin,
                                                                      bool load, bool solid) {
  const Field f = at(root, k.path);
  const std::string given = f.present() ? read_string(rep, f) : k.default_doc;
  fs::path mesh = given;
  if (mesh.is_relative()) {
    const fs::path beside = fs::path(origin).parent_path() / mesh;
    std::error_code ec;
    if (f.present() && fs::exists(beside, ec)) {
      mesh = beside;
    } else if (auto found = find_asset(given)) {
      mesh = *found;
    } else if (f.present()) {
      std::string path;
      for (const fs::path& dir : asset_search_path())
        path += (path.empty() ? "" : ", ") + dir.string();
      rep.fail(f.node, f.path,
               given + ": no such file beside the scene file (" + beside.string() +
                   ") nor in the asset path (" + (path.empty() ? "empty" : path) +
                   "; COVSIM_ASSET_PATH adds folders to it)");
    } else {
      mesh = fs::path(given);
    }
  }
  const std::string resolved = fs::absolute(mesh).lexically_normal().string();
  if (!load) return {resolved, nullptr};
  try {
    auto loaded = std::make_shared<const TriangleMesh>(load_mesh(resolved));
    if (solid) require_solid(*loaded, resolved);
    return {resolved, loaded};
  } catch (const AssetError& e) {
    if (f.present()) rep.fail(f.node, f.path, e.what());
    rep.fail(f.where(), f.path,
             std::string("the default mesh (") + given +
                 ", searched in COVSIM_ASSET_PATH, the installed assets and the build tree): " +
                 e.what());
  }
  return {resolved, nullptr};
}

void read_domain_grid_time(const Reporter& rep, const Field& root, Scene& s) {
  const Field lo_f = at(root, "domain.min");
  const Field hi_f = at(root, "domain.max");
  if (!at(root, "domain").present()) rep.fail(root.where(), "domain", "missing required field");
  if (!lo_f.present()) rep.fail(lo_f.where(), "domain.min", "missing required field");
  if (!hi_f.present()) rep.fail(hi_f.where(), "domain.max", "missing required field");
  const auto lo = read_tuple(rep, lo_f, 2, "[x, y]");
  const auto hi = read_tuple(rep, hi_f, 2, "[x, y]");
  for (std::size_t i = 0; i < 2; ++i) {
    check_range(rep, {lo_f.node[i], join_path(lo_f.path, std::to_string(i)), lo_f.node}, lo[i],
                key("domain.min"));
    check_range(rep, {hi_f.node[i], join_path(hi_f.path, std::to_string(i)), hi_f.node}, hi[i],
                key("domain.max"));
  }
  check(rep, hi[0] > lo[0] && hi[1] > lo[1], hi_f,
        "must exceed domain.min in both coordinates, got min [" + fmt(lo[0]) + ", " + fmt(lo[1]) +
            "] and max [" + fmt(hi[0]) + ", " + fmt(hi[1]) + "]");
  s.domain = Domain{lo[0], lo[1], hi[0], hi[1]};

  const Field res = at(root, "grid.resolution");
  if (!at(root, "grid").present()) rep.fail(root.where(), "grid", "missing required field");
  read_plain_key(rep, root, key("grid.resolution"), s);
  const double h = s.grid_resolution;
  check(rep, h <= std::min(s.domain.width(), s.domain.height()), res,
        "must be at most the domain's shorter side " +
            fmt(std::min(s.domain.width(), s.domain.height())) + " m, got " + fmt(h));
  for (const auto& [side, len] : {std::pair<const char*, double>{"width", s.domain.width()},
                                  std::pair<const char*, double>{"height", s.domain.height()}}) {
    const double n = std::round(len / h);
    // Cell indices are ints; the memory check bounds the total long before this.
    check(rep, n <= 1e8, res,
          std::string("gives ") + fmt(n) + " cells along the domain " + side + ", more than 1e8");
    check(rep, n >= 1.0 && std::abs(len - n * h) <= 1e-6 * h, res,
          std::string("the domain ") + side + " " + fmt(len) + " is not a multiple of " + fmt(h));
  }

  // dt and duration: positive, then against each other, then their own bounds.
  if (!at(root, "time").present()) rep.fail(root.where(), "time", "missing required field");
  const Field dt = at(root, "time.dt");
  const Field dur = at(root, "time.duration");
  if (!dt.present()) rep.fail(dt.where(), "time.dt", "missing required field");
  if (!dur.present()) rep.fail(dur.where(), "time.duration", "missing required field");
  s.dt = read_number(rep, dt);
  s.duration = read_number(rep, dur);
  check(rep, s.dt > 0.0, dt, "must be > 0 s, got " + fmt(s.dt));
  check(rep, s.duration > 0.0, dur, "must be > 0 s, got " + fmt(s.duration));
  check(rep, s.dt <= s.duration, dt,
        "must not exceed time.duration (" + fmt(s.duration) + "), got " + fmt(s.dt));
  // A run takes duration / dt steps exactly: no overshoot, no silent rounding.
  const double steps = s.duration / s.dt;
  check(rep, steps <= 1e9, dur,
        "is " + fmt(steps) + " steps of time.dt = " + fmt(s.dt) + ", more than 1e9");
  check(rep, std::abs(steps - std::round(steps)) <= 1e-6 * std::max(1.0, steps), dur,
        "must be a whole number of time.dt = " + fmt(s.dt) + " steps, got " + fmt(s.duration));
  check_range(rep, dt, s.dt, key("time.dt"));
  check_range(rep, dur, s.duration, key("time.duration"));
}

/// Frame rate and substeps are bounded per control step.
void check_against_dt(const Reporter& rep, const Field& root, const Scene& s) {
  check(rep, s.render.rate * s.dt <= 1.0 + 1e-9, at(root, "render.rate"),
        "must not exceed one frame a step, 1 / time.dt = " + fmt(1.0 / s.dt) + ", got " +
            fmt(s.render.rate));
  check(rep, s.perception_rate * s.dt <= 1.0 + 1e-9, at(root, "avoidance.perception_rate"),
        "must not exceed one frame a step, 1 / time.dt = " + fmt(1.0 / s.dt) + ", got " +
            fmt(s.perception_rate));
  const double fps = s.render.rate * s.render.playback_speed;
  check(rep, fps <= 240.0 + 1e-9, at(root, "render.playback_speed"),
        "gives videos of render.rate x render.playback_speed = " + fmt(fps) +
            " frames/s, more than 240; lower render.rate or this");
  check(rep, fps >= 0.1 - 1e-12, at(root, "render.playback_speed"),
        "gives videos of render.rate x render.playback_speed = " + fmt(fps) +
            " frames/s, fewer than 0.1; raise render.rate or this");
  check(rep, s.physics.substep_hz * s.dt <= 10000.0, at(root, "physics.substep_hz"),
        "asks for more than 10000 substeps a step (time.dt = " + fmt(s.dt) + "), got " +
            fmt(s.physics.substep_hz));
}

/// The overview's size: as given, or D's aspect from the one side given, or 800 px on D's longer
/// side; a side that follows from the aspect is even (video encoders want even sizes).
void read_overview_size(const Reporter& rep, const Field& root, Scene& s) {
  auto whole = [&](const char* path) -> std::optional<int> {
    const Field f = at(root, path);
    if (!f.present()) return std::nullopt;
    const double v = read_number(rep, f);
    check(rep, v == std::floor(v), f, "must be a whole number of pixels, got " + fmt(v));
    check_range(rep, f, v, key(path));
    return static_cast<int>(v);
  };
  const std::optional<int> w = whole("render.overview_size.width");
  const std::optional<int> h = whole("render.overview_size.height");
  const double aspect = s.domain.width() / s.domain.height();
  auto side = [](double v) {
    return std::clamp(2 * static_cast<int>(std::lround(v / 2.0)), 16, 8192);
  };
  constexpr int kLongSide = 800;
  if (w && h) {
    s.render.overview_width = *w;
    s.render.overview_height = *h;
  } else if (w) {
    s.render.overview_width = *w;
    s.render.overview_height = side(*w / aspect);
  } else if (h) {
    s.render.overview_width = side(*h * aspect);
    s.render.overview_height = *h;
  } else if (aspect >= 1.0) {
    s.render.overview_width = kLongSide;
    s.render.overview_height = side(kLongSide / aspect);
  } else {
    s.render.overview_width = side(kLongSide * aspect);
    s.render.overview_height = kLongSide;
  }
}

void read_avoidance(const Reporter& rep, const Field& root, Scene& s) {
  AvoidanceParams& a = s.avoidance;
  a.alpha = s.sensing.alpha;
  const Field rd = at(root, "avoidance.detection_radius");
  a.R_d = rd.present() ? read_number(rep, rd) : s.sensing.R;
  check(rep, a.R_d > a.r, rd,
        "must exceed avoidance.r (" + fmt(a.r) + "), got " + fmt(a.R_d) +
            (rd.present() ? "" : " (defaulted to sensing.range)"));
  check_range(rep, rd, a.R_d, key("avoidance.detection_radius"));
  a.beta = s.sensing.alpha / 2.0;
  if (auto b = read_angle(rep, root, key("avoidance.beta"), 0.0, a.alpha, "sensing half-angle"))
    a.beta = *b;

  const Field ki = at(root, "avoidance.k_i");
  const std::string word =
      ki.present() && ki.node.IsScalar() && ki.node.Tag() != "!" ? ki.node.Scalar() : std::string();
  if (word == "auto") rep.fail(ki.node, ki.path, "'auto' is now called 'paper'");
  if (ki.present() && word != "paper" && word != "tight") {
    double v = 0.0;
    if (!ki.node.IsScalar() || ki.node.Tag() == "!" || !YAML::convert<double>::decode(ki.node, v))
      rep.fail(ki.node, ki.path, "expected a number, 'paper' or 'tight', got " + describe(ki.node));
    a.k_i = read_number(rep, ki);
    check_range(rep, ki, a.k_i, key("avoidance.k_i"));
    s.k_i_rule = KiRule::number;
  } else {
    s.k_i_rule = word == "tight" ? KiRule::tight : KiRule::paper;
    const double bound =
        s.k_i_rule == KiRule::tight
            ? tight_backing_speed_bound(s.sensing, s.coverage.k_u, s.coverage.c_star)
            : backing_speed_bound(s.coverage.k_u, s.sensing.alpha, s.coverage.c_star, s.sensing.R);
    a.k_i = s.k_i_margin * bound;
    const char* what = s.k_i_rule == KiRule::tight ? "tight (k_i_margin x the tight bound"
                                                   : "paper (k_i_margin x bound (27a)";
    check(rep, a.k_i <= kMaxSpeed, ki,
          std::string(what) +
              " from coverage.k_u, coverage.c_star, sensing.range and sensing.half_angle) gives " +
              fmt(a.k_i) + " m/s, more than " + fmt(kMaxSpeed) +
              " m/s; lower those or give k_i as a number");
  }
  s.safety.r = a.r;
  // Where the strategy acts under the safety layer (the lawnmower's give-way, or safe_guard:
  // strategy) its guards against chatter default on, at the values that ended it in every
  // scene (docs/comparison.md, Chatter); elsewhere they have nothing to act on.
  const bool under_layer = s.mode == ControlMode::safe &&
                           (s.controller == ControllerKind::lawnmower || a.strategy_in_safe_mode);
  if (under_layer && !at(root, "avoidance.hysteresis").present()) a.hysteresis = 0.5;
  if (under_layer && !at(root, "avoidance.wedge_hold").present()) a.wedge_hold = 3.0;
}

/// The profile's fields after the scene's overrides: none of the drive's on the ideal
/// profile, a body that holds the wheels, a finite top speed, accelerations the tyres can
/// transmit.
void check_profile(const Reporter& rep, const Field& root, const Scene& s) {
  const RobotProfile& p = s.profile;
  static const char* const kDrive[] = {"robots.wheel_radius",
                                       "robots.track_width",
                                       "robots.wheel_separation_multiplier",
                                       "robots.max_wheel_speed",
                                       "robots.max_linear_velocity",
                                       "robots.max_angular_velocity",
                                       "robots.max_linear_acceleration",
                                       "robots.max_linear_deceleration",
                                       "robots.max_angular_acceleration",
                                       "robots.traction"};
  if (p.ideal) {
    for (const char* path : kDrive) {
      const Field f = at(root, path);
      if (f.present())
        rep.fail(f.node, f.path,
                 "the ideal profile has no wheels (it is the paper's instant unicycle); choose a "
                 "wheeled profile or remove the key");
    }
    return;
  }
  const Field body = at(root, "robots.body_radius");
  const Field track = at(root, "robots.track_width");
  const Field named = at(root, "robots.profile");
  if (p.body_radius < 0.5 * p.track_width) {
    const Field& f = body.present() ? body : track.present() ? track : named;
    rep.fail(f.where(), f.path,
             std::string(body.present() ? "" : "robots.body_radius ") + fmt(p.body_radius) +
                 " m does not fit the drive: the wheels are " + fmt(0.5 * p.track_width) +
                 " m from the axis (track_width / 2)");
  }
  const Field wheel = at(root, "robots.max_wheel_speed");
  const Field radius = at(root, "robots.wheel_radius");
  const double rim = p.wheel_radius * p.max_wheel_speed;
  check(rep, rim <= kMaxSpeed, wheel.present() ? wheel : radius,
        "gives a top speed (wheel_radius x max_wheel_speed) of " + fmt(rim) + " m/s, more than " +
            fmt(kMaxSpeed) + " m/s");
  // The tyres transmit at most mu m g: an acceleration limit above mu g is one the drive
  // cannot realise. Refused rather than clamped, so that the limit a run uses is the one its
  // scene states; pointed at the key that broke it (the acceleration, else the traction, else
  // the track for the turn, else the profile).
  auto four = [](double v) {  // derived values, to four digits
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return std::string(buf);
  };
  const Field mu = at(root, "robots.traction");
  const double grip = traction_acceleration(p);
  const std::string within = "more than the tyres can transmit: traction x g = " + fmt(p.traction) +
                             " x " + fmt(kGravity) + " m/s^2 = " + four(grip) + " m/s^2";
  auto blame = [&](const Field& own, const Field& also) -> const Field& {
    return own.present() ? own : mu.present() ? mu : also.present() ? also : named;
  };
  for (const auto& [path, value] :
       {std::pair<const char*, double>{"robots.max_linear_acceleration", p.max_linear_acceleration},
        {"robots.max_linear_deceleration", p.max_linear_deceleration}}) {
    const Field lin = at(root, path);
    check(rep, value <= grip, blame(lin, lin),
          (lin.present() ? std::string() : std::string(path) + " ") + fmt(value) + " m/s^2 is " +
              within);
  }
  const Field ang = at(root, "robots.max_angular_acceleration");
  const double rim_accel = p.max_angular_acceleration * 0.5 * p.track_width;
  check(rep, rim_accel <= grip, blame(ang, track),
        std::string(ang.present() ? "" : "robots.max_angular_acceleration ") +
            fmt(p.max_angular_acceleration) +
            " rad/s^2 accelerates the wheels' contact lines (track_width / 2 = " +
            fmt(0.5 * p.track_width) + " m from the axis) at " + four(rim_accel) + " m/s^2, " +
            within);
}

void read_obstacles(const Reporter& rep, const Field& root, Scene& s) {
  const Field f = at(root, "obstacles");
  if (!f.present()) return;
  const YAML::Node& seq = bounded_sequence(rep, f, kMaxObstacles);
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const Field item{seq[i], join_path(f.path, std::to_string(i)), seq};
    Obstacle o;
    const Field c = at(item, "centre");
    if (!c.present()) rep.fail(item.node, c.path, "missing required field");
    const auto xy = read_tuple(rep, c, 2, "[x, y]");
    for (std::size_t j = 0; j < 2; ++j) {
      check_range(rep, {c.node[j], join_path(c.path, std::to_string(j)), c.node}, xy[j],
                  key("obstacles.*.centre"));
    }
    o.centre = Eigen::Vector2d(xy[0], xy[1]);
    const Field r = at(item, "radius");
    if (!r.present()) rep.fail(item.node, r.path, "missing required field");
    o.radius = read_number(rep, r);
    check_range(rep, r, o.radius, key("obstacles.*.radius"));
    const Field h = at(item, "height");
    if (h.present()) {
      o.height = read_number(rep, h);
      // The rear rays run at half the lowest obstacle or wall: it must reach the robots' hulls.
      check_range(rep, h, o.height, key("obstacles.*.height"));
    }
    // Nearest point of D to the centre: an obstacle that misses D changes nothing but cost.
    const double nx = std::clamp(o.centre.x(), s.domain.xmin, s.domain.xmax);
    const double ny = std::clamp(o.centre.y(), s.domain.ymin, s.domain.ymax);
    check(rep, std::hypot(o.centre.x() - nx, o.centre.y() - ny) < o.radius, c,
          "obstacle at (" + fmt(o.centre.x()) + ", " + fmt(o.centre.y()) + ") with radius " +
              fmt(o.radius) + " lies wholly outside the domain");
    s.obstacles.push_back(o);
  }
}

/// robots.body_radius where the file or an override gives it, else the key that chose the
/// profile it comes from: a message about the body's size points there.
Field body_radius_field(const Field& root) {
  const Field body = at(root, "robots.body_radius");
  if (body.present()) return body;
  const Field profile = at(root, "robots.profile");
  return profile.present() ? profile : at(root, "robots");
}

/// The body radius as a message's subject: its own field says only the number.
std::string body_radius_text(const Field& f, double body_radius) {
  return f.path == "robots.body_radius"
             ? fmt(body_radius) + " m"
             : "robots.body_radius " + fmt(body_radius) + " m (the profile's)";
}

/// Robots placed from the seed (core/placement.hpp), at least max(clearance, detection radius)
/// apart where D holds them; else at least the clearance apart, with a warning in `warnings`.
/// A placement that fails is reported on the key to change.
std::vector<Pose> placed_robots(const Reporter& rep, const Field& root, const Field& where,
                                const Placement& pl, std::uint64_t seed, const Domain& d,
                                double body_radius, double detection_radius,
                                const std::vector<Obstacle>& obstacles,
                                std::vector<std::string>& warnings) {
  // Never closer than the overlap and inside-D checks allow, whatever the file says.
  PlacementRequest request;
  request.count = pl.count;
  request.margin = std::max(pl.margin, body_radius);
  request.between = std::max(pl.clearance, 2.0 * body_radius);
  request.spread = detection_radius;
  request.from_surface = std::max(pl.clearance, body_radius);
  request.seed = seed;
  const double margin = request.margin, between = request.between;
  const PlacementResult placed = place_robots(request, d, obstacles);
  const double w = placed.width, h = placed.height;
  // Which key sets each distance: the one to name, and the one to lower.
  const bool body_sets_margin = body_radius > pl.margin;
  const bool body_sets_between = 2.0 * body_radius > pl.clearance;
  const std::string margin_key = body_sets_margin ? "margin (robots.body_radius)" : "margin";
  const std::string between_key = body_sets_between ? "2 x robots.body_radius" : "clearance";
  std::string lower = "; lower count";
  if (body_sets_between || body_sets_margin) lower += ", robots.body_radius";
  if (!body_sets_between) lower += ", clearance (" + fmt(pl.clearance) + ")";
  if (!body_sets_margin) lower += ", margin (" + fmt(pl.margin) + ")";
  const double shorter = std::min(d.width(), d.height());
  switch (placed.outcome) {
    case PlacementOutcome::no_room: {
      if (body_sets_margin) {
        const Field body = body_radius_field(root);
        rep.fail(body.where(), body.path,
                 body_radius_text(body, body_radius) +
                     " leaves no room to place robots: their centres keep body_radius from "
                     "every edge, so it must be less than half the domain's shorter side (" +
                     fmt(0.5 * shorter) + " m)");
      }
      const Field m = at(root, "robots.placement.margin");
      rep.fail(m.where(), m.path,
               fmt(margin) + " m leaves no room inside the " + fmt(d.width()) + " x " +
                   fmt(d.height()) +
                   " m domain: placed robots keep it from every edge, so it must be less than "
                   "half the domain's shorter side (" +
                   fmt(0.5 * shorter) + " m)");
    }
    case PlacementOutcome::cannot_pack:
      rep.fail(where.where(), where.path,
               std::to_string(pl.count) + " robots at least " + fmt(between) + " m (" +
                   between_key + ") apart cannot fit in the " + fmt(w) + " x " + fmt(h) +
                   " m left inside the " + fmt(margin) + " m " + margin_key + lower);
    case PlacementOutcome::no_spot:
      rep.fail(where.where(), where.path,
               "could not place robot " + std::to_string(placed.failed) + " of " +
                   std::to_string(pl.count) + " at least " + fmt(between) + " m (" + between_key +
                   ") apart after " + std::to_string(kPlacementAttempts) + " attempts" + lower);
    case PlacementOutcome::close: {
      std::ostringstream os;
      os.precision(3);
      os << where.path << ": " << pl.count << " robots do not fit " << fmt(detection_radius)
         << " m (avoidance.detection_radius) apart in the " << fmt(w) << " x " << fmt(h)
         << " m inside the margin; placed at least " << fmt(between) << " m apart ("
         << (body_sets_between ? "2 x robots.body_radius" : "robots.placement.clearance")
         << "), the closest two " << placed.closest
         << " m apart, so some start inside each other's avoidance zone";
      warnings.push_back(os.str());
      break;
    }
    case PlacementOutcome::spread:
      break;
  }
  return placed.poses;
}

/// A robot whose heading lies on a mirror axis of the grid (a multiple of pi/4, to 1e-9 rad)
/// lays a print mirror-symmetric about its heading: law (11)'s omega is then exactly zero and
/// it creeps along its axis until the supervisor sends it away (30 s and more). A seeded turn
/// of at most robots.heading_jitter breaks the symmetry; the turned poses are the resolved
/// scene's, so scene.yaml reads back to the same run and is not turned again.
void break_axis_symmetry(Scene& s) {
  if (!(s.heading_jitter > 0.0)) return;
  std::mt19937_64 rng(s.seed ^ 0x9e3779b97f4a7c15ULL);
  std::uniform_real_distribution<double> draw(-1.0, 1.0);
  for (Pose& q : s.robots) {
    const double steps = q.theta / (kPi / 4.0);
    const double off = std::abs(steps - std::round(steps)) * (kPi / 4.0);
    if (off > 1e-9) continue;
    double turn = 0.0;
    while (std::abs(turn) < 0.1 * s.heading_jitter) turn = s.heading_jitter * draw(rng);
    q.theta += turn;
  }
}

/// Poses given, or placed from the seed; each inside D and clear of the others and the obstacles.
void read_robots(const Reporter& rep, const Field& root, Scene& s) {
  const Field robots = at(root, "robots");
  if (!robots.present()) rep.fail(root.where(), "robots", "missing required field");
  const Field poses = at(root, "robots.poses");
  const Field placement = at(root, "robots.placement");
  if (poses.present() && placement.present())
    rep.fail(placement.node, placement.path,
             "give either robots.poses or robots.placement, not both");
  if (!poses.present() && !placement.present())
    rep.fail(robots.node, "robots", "missing robots.poses or robots.placement (give exactly one)");
  // A robot's centre keeps body_radius from every edge of D. A body too large for D fits
  // nowhere, and the pose and placement checks below would each blame their own field.
  const double br = s.profile.body_radius;
  const double shorter = std::min(s.domain.width(), s.domain.height());
  if (2.0 * br > shorter) {
    const Field body = body_radius_field(root);
    rep.fail(body.where(), body.path,
             body_radius_text(body, br) + " does not fit in the " + fmt(s.domain.width()) + " x " +
                 fmt(s.domain.height()) +
                 " m domain: a robot's centre keeps body_radius from every edge, so it must be at "
                 "most half the domain's shorter side (" +
                 fmt(0.5 * shorter) + " m)");
  }
  std::vector<Field> where;  // per robot, for the checks below
  if (poses.present()) {
    const YAML::Node& seq = bounded_sequence(rep, poses, kMaxRobots);
    check(rep, seq.size() > 0, poses, "the robot list is empty; give at least one pose");
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const Field pf{seq[i], join_path(poses.path, std::to_string(i)), seq};
      const auto v = read_tuple(rep, pf, 3, "[x, y, theta]");
      check_range(rep, {pf.node[2], join_path(pf.path, "2"), pf.node}, v[2], key("robots.poses"),
                  "rad");
      s.robots.push_back(Pose{v[0], v[1], v[2]});
      where.push_back(pf);
    }
  } else {
    Placement pl;
    const Field cf = at(root, "robots.placement.count");
    if (!cf.present()) rep.fail(cf.where(), cf.path, "missing required field");
    const long long n = read_integer(rep, cf);
    check(rep, n >= 1 && n <= static_cast<long long>(kMaxRobots), cf,
          "must be an integer in [1, " + std::to_string(kMaxRobots) +
              "] (the robot list is empty otherwise), got " + std::to_string(n));
    pl.count = static_cast<int>(n);
    for (const auto& [name, value] :
         {std::pair<const char*, double*>{"clearance", &pl.clearance}, {"margin", &pl.margin}}) {
      const Field f = at(root, std::string("robots.placement.") + name);
      if (!f.present()) continue;
      *value = read_number(rep, f);
      check_range(rep, f, *value, key(std::string("robots.placement.") + name));
    }
    s.robots = placed_robots(rep, root, placement, pl, s.seed, s.domain, br, s.avoidance.R_d,
                             s.obstacles, s.warnings);
    s.placement = pl;
    where.assign(s.robots.size(), placement);
  }
  const Domain& d = s.domain;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const Pose& q = s.robots[i];
    const std::string name =
        "robot " + std::to_string(i) + " at (" + fmt(q.x) + ", " + fmt(q.y) + ")";
    check(rep, q.x - d.xmin >= br && d.xmax - q.x >= br && q.y - d.ymin >= br && d.ymax - q.y >= br,
          where[i], name + " is not at least body_radius " + fmt(br) + " inside the domain");
    for (std::size_t j = 0; j < i; ++j) {
      const double dist = (q.position() - s.robots[j].position()).norm();
      check(rep, dist >= 2.0 * br, where[i],
            name + " overlaps robot " + std::to_string(j) + ": centre distance " + fmt(dist) +
                " < 2 * body_radius = " + fmt(2.0 * br));
    }
    for (std::size_t j = 0; j < s.obstacles.size(); ++j) {
      const Obstacle& o = s.obstacles[j];
      const double dist = (q.position() - o.centre).norm();
      check(rep, dist >= o.radius + br, where[i],
            name + " overlaps obstacle " + std::to_string(j) + ": distance from its centre " +
                fmt(dist) + " < radius + body_radius = " + fmt(o.radius + br));
    }
  }
}

void read_outputs(const Reporter& rep, const Field& root, Scene& s) {
  const Field times = at(root, "outputs.heatmap_times");
  if (times.present()) {
    const YAML::Node& seq = bounded_sequence(rep, times, kMaxHeatmapTimes);
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const Field tf{seq[i], join_path(times.path, std::to_string(i)), seq};
      const double t = read_number(rep, tf);
      check_range(rep, tf, t, key("outputs.heatmap_times"));
      s.outputs.heatmap_times.push_back(t);
    }
  }
  // Checked with the default too: a large domain at the default scale is as big.
  const Field ppm = at(root, "outputs.pixels_per_metre");
  const double scale = s.outputs.heatmap_pixels_per_metre;
  const double pixels = s.domain.width() * s.domain.height() * scale * scale;
  check(rep, pixels <= kMaxHeatmapPixels, ppm,
        "makes heatmaps of " + fmt(pixels) + " pixels for this " + fmt(s.domain.width()) + " x " +
            fmt(s.domain.height()) + " m domain at " + fmt(scale) + " pixels a metre" +
            (ppm.present() ? "" : " (the default)") +
            ", more than 1e8; lower outputs.pixels_per_metre");
}

/// The 0-based line where a second document starts, or -1. Counted by the markers rather than
/// with YAML::LoadAll, which loops for ever on some inputs (a lone ',').
int second_document_line(const std::string& yaml) {
  bool content = false;
  bool ended = false;  // a '...' closed the document
  std::istringstream in(yaml);
  int line = 0;
  for (std::string l; std::getline(in, l); ++line) {
    const auto marker = [&](const char* m) {
      return l.rfind(m, 0) == 0 && (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    };
    if (marker("---")) {
      if (content || ended) return line;
      continue;
    }
    if (marker("...")) {
      ended = content;
      continue;
    }
    const std::size_t first = l.find_first_not_of(" \t\r");
    if (first == std::string::npos || l[first] == '#') continue;
    if (ended) return line;
    content = true;
  }
  return -1;
}

/// What the scene's controller implies. isotropic: the disk footprint, which no camera's view
/// models (occlusion refused), and a supervisor stand-off of at most half the disk's radius, so
/// that the disk centred on the robot reaches the point it is sent to see.
void resolve_controller(const Reporter& rep, const Field& root, Scene& s) {
  if (s.controller != ControllerKind::isotropic) return;
  check(rep, !s.occlusion, at(root, "sensing.occlusion"),
        "true is not supported with controller: isotropic: its disk footprint senses all round the "
        "robot, which no forward camera's view models; set sensing.occlusion: false or "
        "controller: paper");
  s.sensing.shape = FootprintShape::disk;
  s.supervisor.standoff = std::min(s.supervisor.standoff, 0.5 * disk_radius(s.sensing));
}

Scene build_scene(const YAML::Node& root_node, const Reporter& rep, const std::string& origin) {
  if (!root_node.IsDefined() || root_node.IsNull())
    rep.fail_line(-1, "the scene is empty; expected a map of settings");
  if (!root_node.IsMap())
    rep.fail(root_node, "",
             "expected a map of settings at the top level, got " + describe(root_node));
  const Field root{root_node, "", root_node};
  validate(rep, root, "");
  Scene s;
  s.source_path = origin;
  read_name_and_seed(rep, root, origin, s);
  for (const Key& k : keys()) {
    // The grid and the time step are read with the checks that span them, below.
    const bool spanning =
        k.path == "grid.resolution" || k.path == "time.dt" || k.path == "time.duration";
    if (is_plain(k.kind) && !spanning) read_plain_key(rep, root, k, s);
  }
  std::tie(s.render.obstacle_mesh, s.obstacle_mesh_data) =
      read_mesh(rep, root, key("render.obstacle_mesh"), origin, s.render.enabled, false);
  std::tie(s.robot_mesh, s.robot_mesh_data) =
      read_mesh(rep, root, key("robots.mesh"), origin, true, true);
  read_domain_grid_time(rep, root, s);
  check_against_dt(rep, root, s);
  read_overview_size(rep, root, s);
  check_profile(rep, root, s);
  read_avoidance(rep, root, s);
  read_obstacles(rep, root, s);
  read_robots(rep, root, s);
  break_axis_symmetry(s);
  read_outputs(rep, root, s);
  resolve_controller(rep, root, s);
  return s;
}

}  // namespace

Scene load_scene_text(const std::string& yaml, const std::string& origin,
                      const std::vector<Override>& overrides) {
  const Reporter rep(origin);
  const auto separators = static_cast<std::size_t>(
      std::count_if(yaml.begin(), yaml.end(), [](char c) { return c == ',' || c == '\n'; }));
  if (separators > kMaxSceneSeparators)
    rep.fail_line(
        -1, "the scene has " + std::to_string(separators) + " list entries and lines, more than " +
                std::to_string(kMaxSceneSeparators) + "; a scene file holds settings, not data");
  if (const int line = second_document_line(yaml); line >= 0)
    rep.fail_line(
        line,
        "a second YAML document starts here; a scene is one document (remove the '---' separator)");
  check_flow_nesting(rep, yaml);
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    fail_parse(rep, e);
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
  const auto st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found)
    throw SceneError(path + ": cannot open scene file: " + std::strerror(ENOENT));
  if (st.type() == fs::file_type::directory)
    throw SceneError(path + ": cannot read scene file: " + std::strerror(EISDIR));
  if (!ec && st.type() != fs::file_type::regular)
    throw SceneError(path +
                     ": cannot read scene file: not a regular file (a device, pipe or socket)");
  if (!ec) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > kMaxSceneBytes)
      throw SceneError(path + ": cannot read scene file: " + std::to_string(size) +
                       " bytes, more than the " + std::to_string(kMaxSceneBytes) +
                       " a scene file may have");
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

}  // namespace covsim
