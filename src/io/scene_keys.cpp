// The table of scene keys, joined from its sections (scene_keys_sections.hpp), and the
// look-ups the reader and writer make in it.
#include "covsim/io/scene_keys.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>

#include "covsim/io/scene_keys_sections.hpp"
#include "covsim/io/scene_table.hpp"

namespace covsim {
namespace scene_table {
namespace {

std::vector<Key> make_keys() {
  using Section = std::vector<Key> (*)();
  constexpr Section sections[] = {
      run_keys,
      domain_keys,
      grid_keys,
      time_keys,
      sensing_keys,
      coverage_keys,
      avoidance_keys,
      safety_keys,
      supervisor_keys,
      limits_keys,
      robots_keys,
      robots_drive_keys,
      robots_placement_keys,
      obstacles_keys,
      physics_keys,
      outputs_keys,
      render_keys,
      render_view_keys,
  };
  std::vector<Key> out;
  for (Section section : sections) {
    std::vector<Key> part = section();
    out.insert(out.end(), std::make_move_iterator(part.begin()),
               std::make_move_iterator(part.end()));
  }
  return out;
}

}  // namespace

const std::vector<Key>& keys() {
  static const std::vector<Key> table = make_keys();
  return table;
}

const Key& key(const std::string& path) {
  for (const Key& k : keys()) {
    if (k.path == path) return k;
  }
  throw std::logic_error("scene key table has no '" + path + "'");
}

std::vector<std::string> children(const std::string& prefix) {
  std::vector<std::string> out;
  const std::string head = prefix.empty() ? "" : prefix + ".";
  for (const Key& k : keys()) {
    if (k.path.compare(0, head.size(), head) != 0 || k.path.size() == head.size()) continue;
    const std::string rest = k.path.substr(head.size());
    const std::string name = rest.substr(0, rest.find('.'));
    if (name == "*") continue;
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
    if (name == rest && (k.kind == Kind::angle || k.kind == Kind::derived_angle))
      out.push_back(name + "_deg");
  }
  return out;
}

}  // namespace scene_table

const char* to_string(ControllerKind c) {
  switch (c) {
    case ControllerKind::paper:
      return "paper";
    case ControllerKind::isotropic:
      return "isotropic";
    case ControllerKind::lawnmower:
      return "lawnmower";
    case ControllerKind::voronoi:
      return "voronoi";
  }
  return "paper";
}

}  // namespace covsim
