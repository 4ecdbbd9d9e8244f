// The sections of the scene key table, one per top-level section of the scene file (a big one
// split by sub-area), and what their rows share: the common ranges and the get/set pairs.
// Private to the scene_keys*.cpp files: the macros below are not for the rest of src/io.
#pragma once

#include <vector>

#include "covsim/io/scene_table.hpp"

namespace covsim::scene_table {

constexpr Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
constexpr Range closed(double lo, double hi) { return {lo, hi, false, false}; }
constexpr Range open(double lo, double hi) { return {lo, hi, true, true}; }
inline constexpr Range kNone{};
inline constexpr Range kLength = open_closed(0.0, kMaxLength);
inline constexpr Range kGain = open_closed(0.0, kMaxGain);
inline constexpr Range kSpeed = open_closed(0.0, kMaxSpeed);
inline constexpr Range kTime = open_closed(0.0, kMaxTime);

// get/set pairs for a Scene member of each plain kind.
#define COVSIM_NUMBER(member) \
  [](const Scene& s) {        \
    Value v;                  \
    v.number = s.member;      \
    return v;                 \
  },                          \
      [](Scene& s, const Value& v) { s.member = v.number; }
#define COVSIM_INTEGER(member) \
  [](const Scene& s) {         \
    Value v;                   \
    v.integer = s.member;      \
    return v;                  \
  },                           \
      [](Scene& s, const Value& v) { s.member = static_cast<decltype(s.member)>(v.integer); }
#define COVSIM_BOOL(member) \
  [](const Scene& s) {      \
    Value v;                \
    v.flag = s.member;      \
    return v;               \
  },                        \
      [](Scene& s, const Value& v) { s.member = v.flag; }
#define COVSIM_OPTIONAL(member) \
  [](const Scene& s) {          \
    Value v;                    \
    v.maybe = s.member;         \
    return v;                   \
  },                            \
      [](Scene& s, const Value& v) { s.member = v.maybe; }
#define COVSIM_ENUM(member, type)                  \
  [](const Scene& s) {                             \
    Value v;                                       \
    v.choice = static_cast<std::size_t>(s.member); \
    return v;                                      \
  },                                               \
      [](Scene& s, const Value& v) { s.member = static_cast<type>(v.choice); }
#define COVSIM_TEXT(member) \
  [](const Scene& s) {      \
    Value v;                \
    v.text = s.member;      \
    return v;               \
  },                        \
      [](Scene& s, const Value& v) { s.member = v.text; }

// A drive field of the profile: written for wheeled profiles only (the ideal profile refuses
// them), read as an override of the profile's value.
#define COVSIM_DRIVE(field)                          \
  [](const Scene& s) {                               \
    Value v;                                         \
    if (!s.profile.ideal) v.maybe = s.profile.field; \
    return v;                                        \
  },                                                 \
      [](Scene& s, const Value& v) {                 \
        if (v.maybe) s.profile.field = *v.maybe;     \
      }

// make_keys() (scene_keys.cpp) joins the sections in this order, which is the order of the
// reference document, of `covsim defaults` and of reading the plain keys.

// scene_keys_run.cpp
std::vector<Key> run_keys();  ///< the top-level keys: name, seed, mode, controller, ...
std::vector<Key> domain_keys();
std::vector<Key> grid_keys();
std::vector<Key> time_keys();
// scene_keys_control.cpp
std::vector<Key> sensing_keys();
std::vector<Key> coverage_keys();
std::vector<Key> avoidance_keys();
// scene_keys_safety.cpp
std::vector<Key> safety_keys();
std::vector<Key> supervisor_keys();
std::vector<Key> limits_keys();
// scene_keys_robots.cpp
std::vector<Key> robots_keys();            ///< robots.profile and the body
std::vector<Key> robots_drive_keys();      ///< mass, wheels, drive limits, traction, friction
std::vector<Key> robots_placement_keys();  ///< robots.poses and robots.placement.*
std::vector<Key> obstacles_keys();
std::vector<Key> physics_keys();
// scene_keys_outputs.cpp
std::vector<Key> outputs_keys();
std::vector<Key> render_keys();       ///< what is rendered and written
std::vector<Key> render_view_keys();  ///< the robot camera, the overview's size, the obstacle mesh

}  // namespace covsim::scene_table
