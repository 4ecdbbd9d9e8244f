// The resolved scene as YAML, its hash, and the documents made from the key table.
#include <cstdio>
#include <sstream>

#include "covsim/io/assets.hpp"
#include "covsim/io/scene.hpp"
#include "covsim/io/scene_keys.hpp"
#include "covsim/io/scene_table.hpp"
#include "covsim/io/yaml_fields.hpp"

namespace covsim {
namespace {

using namespace scene_table;
using yaml_fields::fmt;

YAML::Node scalar(const std::string& text) { return YAML::Node(text); }

YAML::Node flow_numbers(const std::vector<double>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double x : v) n.push_back(scalar(fmt(x)));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

/// The node of a plain value, or an undefined node when there is nothing to write.
YAML::Node value_node(const Key& k, const Value& v) {
  switch (k.kind) {
    case Kind::number:
    case Kind::angle:
    case Kind::derived_number:
    case Kind::derived_angle:
      return scalar(fmt(v.number));
    case Kind::k_i:  // the rule's name, so that the file reloads to the same rule
      return scalar(v.text.empty() ? fmt(v.number) : v.text);
    case Kind::integer:
      return scalar(std::to_string(v.integer));
    case Kind::boolean:
      return scalar(v.flag ? "true" : "false");
    case Kind::choice:
      return scalar(k.choices.at(v.choice));
    case Kind::optional_number:
      return v.maybe ? scalar(fmt(*v.maybe)) : YAML::Node(YAML::NodeType::Undefined);
    case Kind::name:
    case Kind::seed:
      return scalar(v.text);
    case Kind::mesh: {
      // Named from the asset path where it lies there, so that the file runs on any machine.
      const std::optional<std::string> name = asset_name(v.text);
      return scalar(name ? *name : v.text);
    }
    case Kind::point:
      return flow_numbers(v.numbers);
    default:
      return YAML::Node(YAML::NodeType::Undefined);
  }
}

/// The map at a dotted path below `root`, made on the way.
YAML::Node map_at(YAML::Node root, const std::string& dotted) {
  YAML::Node cur = root;
  std::stringstream parts(dotted);
  for (std::string c; std::getline(parts, c, '.');) {
    if (!cur[c]) cur[c] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next = cur[c];
    cur.reset(next);
  }
  return cur;
}

void put(YAML::Node root, const std::string& path, const YAML::Node& value) {
  const std::size_t dot = path.rfind('.');
  YAML::Node parent = dot == std::string::npos ? root : map_at(root, path.substr(0, dot));
  parent[dot == std::string::npos ? path : path.substr(dot + 1)] = value;
}

YAML::Node lists_node(const Key& k, const Scene& s) {
  YAML::Node n(YAML::NodeType::Sequence);
  if (k.kind == Kind::poses) {
    for (const Pose& q : s.robots) n.push_back(flow_numbers({q.x, q.y, q.theta}));
  } else if (k.kind == Kind::obstacles) {
    for (const Obstacle& o : s.obstacles) {
      YAML::Node m(YAML::NodeType::Map);
      m["centre"] = flow_numbers({o.centre.x(), o.centre.y()});
      m["radius"] = scalar(fmt(o.radius));
      m["height"] = scalar(fmt(o.height));
      m.SetStyle(YAML::EmitterStyle::Flow);
      n.push_back(m);
    }
  } else if (k.kind == Kind::times) {
    for (double t : s.outputs.heatmap_times) n.push_back(scalar(fmt(t)));
  }
  if (k.kind == Kind::times || n.size() == 0) n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node scene_node(const Scene& s) {
  YAML::Node root(YAML::NodeType::Map);
  for (const Key& k : keys()) {
    if (k.path.find('*') != std::string::npos || k.kind == Kind::placement) continue;
    const YAML::Node v = k.get ? value_node(k, k.get(s)) : lists_node(k, s);
    if (v.IsDefined()) put(root, k.path, v);
  }
  return root;
}

std::string emit(const YAML::Node& root) {
  YAML::Emitter out;
  out.SetIndent(2);
  out << root;
  return std::string(out.c_str()) + "\n";
}

std::string kind_text(const Key& k) {
  switch (k.kind) {
    case Kind::number:
    case Kind::derived_number:
      return "number";
    case Kind::integer:
    case Kind::seed:
      return "integer";
    case Kind::boolean:
      return "true or false";
    case Kind::choice: {
      std::string out;
      for (std::size_t i = 0; i < k.choices.size(); ++i)
        out += (i ? " \\| " : "") + std::string(k.choices[i]);
      return out;
    }
    case Kind::angle:
    case Kind::derived_angle:
      return "angle (rad; `_deg`: degrees)";
    case Kind::optional_number:  // a profile's field is never absent: the profile has it
      return k.default_doc && std::string(k.default_doc) == "the profile's" ? "number"
                                                                            : "number or absent";
    case Kind::name:
      return "name";
    case Kind::point:
      return "[x, y]";
    case Kind::mesh:
      return "mesh file";
    case Kind::k_i:
      return "number, `paper` or `tight`";
    case Kind::poses:
      return "list of [x, y, theta]";
    case Kind::placement:
      return k.path == "robots.placement.count" ? "integer" : "number";
    case Kind::obstacles:
      return "list of maps";
    case Kind::times:
      return "list of numbers";
  }
  return "";
}

std::string range_text(const Key& k) {
  const Range& r = k.range;
  if (r.lo == 0.0 && r.hi == 0.0) return "";
  const auto b = [&](double v) {
    if (v == kPi / 2) return std::string("pi/2");
    if (v == -kPi / 2) return std::string("-pi/2");
    if (v == 4 * kPi) return std::string("4 pi");
    if (v == -4 * kPi) return std::string("-4 pi");
    if (v > 1e300) return std::string("inf");
    return fmt(v);
  };
  return std::string(r.open_lo ? "(" : "[") + b(r.lo) + ", " + b(r.hi) + (r.open_hi ? ")" : "]");
}

std::string default_text(const Key& k) {
  if (k.default_doc) return k.default_doc;
  if (k.required) return "required";
  if (!k.get) return "";
  const YAML::Node v = value_node(k, k.get(Scene{}));
  if (!v.IsDefined()) return "";
  if (v.IsScalar()) return v.Scalar();
  YAML::Emitter out;
  out << v;
  return out.c_str();
}

}  // namespace

std::string scene_to_yaml(const Scene& s) {
  std::string head = "# covsim resolved scene (from " + s.source_path +
                     "): every default filled, poses explicit\n";
  if (s.k_i_rule != KiRule::number) {
    head += std::string("# avoidance.k_i: ") + (s.k_i_rule == KiRule::paper ? "paper" : "tight") +
            " gives " + fmt(s.avoidance.k_i) + " m/s\n";
  }
  if (s.placement) {
    head += "# robots placed from seed " + std::to_string(s.seed) + ": count " +
            std::to_string(s.placement->count) + ", clearance " + fmt(s.placement->clearance) +
            ", margin " + fmt(s.placement->margin) + "\n";
  }
  return head + emit(scene_node(s));
}

std::string scene_hash(const Scene& s) {
  // The settings only: the source path and the comments do not count.
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : emit(scene_node(s))) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<std::string> scene_key_paths() {
  std::vector<std::string> out;
  for (const Key& k : keys()) {
    out.push_back(k.path);
    if (k.kind == Kind::angle || k.kind == Kind::derived_angle) out.push_back(k.path + "_deg");
  }
  return out;
}

std::string scene_reference_markdown() {
  std::ostringstream md;
  md << "# Scene file reference\n\n"
     << "Generated from the key table in `src/io/scene_keys.cpp` (`covsim reference` prints it; a "
        "test\n"
     << "fails when this file and the table disagree). A scene is one YAML document; unknown keys "
        "are\n"
     << "errors. `covsim defaults` prints a valid scene with every key at its default. Ranges: `(` "
        "and\n"
     << "`)` exclude the bound, `[` and `]` include it. `*` stands for a list index.\n\n"
     << "Checks that span keys: `domain.max` exceeds `domain.min`; the domain's sides are "
        "multiples of\n"
     << "`grid.resolution` (at most 1e8 cells a side); `time.dt` <= `time.duration`, a whole "
        "number of\n"
     << "steps (at most 1e9); `render.rate` and `avoidance.perception_rate` at most one frame a "
        "step;\n"
     << "videos of `render.rate` x `render.playback_speed` from 0.1 to 240 frames/s; a robot "
        "mosaic at\n"
     << "most 8192 px a side and 35.7 Mpx (checked at run start); at most 10000 physics "
        "substeps a\n"
     << "step; `avoidance.detection_radius` > `avoidance.r`; `avoidance.beta` < "
        "`sensing.half_angle`;\n"
     << "`k_i: paper` and `k_i: tight` at most 1e4 m/s; robots at least `robots.body_radius` "
        "inside D and\n"
     << "apart, clear of obstacles; placed robots at least `avoidance.detection_radius` apart "
        "where D\n"
     << "holds them, else at least `robots.placement.clearance` (with a warning); the `ideal` "
        "profile\n"
     << "takes no drive keys (`wheel_radius`, `track_width`, `wheel_separation_multiplier`,\n"
     << "`max_wheel_speed`, `max_linear_velocity`, `max_angular_velocity`, "
        "`max_linear_acceleration`,\n"
     << "`max_linear_deceleration`, `max_angular_acceleration`, `traction`); "
        "`robots.body_radius` >=\n"
     << "`robots.track_width` / 2; a top speed `wheel_radius` x `max_wheel_speed` at most 1e4 "
        "m/s;\n"
     << "`max_linear_acceleration`, `max_linear_deceleration` and `max_angular_acceleration` x\n"
     << "`track_width` / 2 at most `traction` x 9.81 m/s^2 (what the tyres transmit); heatmaps at "
        "most\n"
     << "1e8 pixels; at most 10000\n"
     << "robots, obstacles and heatmap times; a "
        "run's estimated memory within `--max-memory`.\n\n";
  std::string section = "-";
  for (const Key& k : keys()) {
    const std::string top = k.path.substr(0, k.path.find('.'));
    const std::string sec = k.path.find('.') == std::string::npos ? "" : top;
    if (sec != section) {
      section = sec;
      md << "\n## " << (sec.empty() ? "Top level" : "`" + sec + "`") << "\n\n"
         << "| key | type | default | range | unit | meaning |\n| --- | --- | --- | --- | --- | "
            "--- |\n";
    }
    md << "| `" << k.path << "` | " << kind_text(k) << " | " << default_text(k) << " | "
       << range_text(k) << " | " << k.unit << " | " << k.doc << " |\n";
  }
  return md.str();
}

std::string default_scene_yaml() {
  YAML::Node root(YAML::NodeType::Map);
  const Scene defaults;
  for (const Key& k : keys()) {
    if (k.path.find('*') != std::string::npos || k.kind == Kind::placement || k.kind == Kind::name)
      continue;
    YAML::Node v(YAML::NodeType::Undefined);
    if (k.example) {
      v = YAML::Load(k.example);
      if (v.IsSequence()) v.SetStyle(YAML::EmitterStyle::Flow);
    } else if (k.kind == Kind::k_i) {
      v = scalar("paper");
    } else if (k.kind == Kind::derived_number || k.kind == Kind::derived_angle) {
      continue;  // their defaults follow other keys
    } else if (k.kind == Kind::mesh) {
      v = scalar(k.default_doc);
    } else if (k.get) {
      v = value_node(k, k.get(defaults));
    }
    if (v.IsDefined()) put(root, k.path, v);
  }
  return "# covsim defaults: every scene key at its default (docs/scene-reference.md explains "
         "each).\n"
         "# robots.poses may be replaced by robots.placement: {count: N, clearance: 3.5, margin: "
         "1}.\n"
         "# avoidance.detection_radius defaults to sensing.range, avoidance.beta to half of\n"
         "# sensing.half_angle; limits.u_max and limits.omega_max are absent (no limit).\n" +
         emit(root);
}

}  // namespace covsim
