// The scene keys as a user reads them: the reference document and a defaults file, both
// made from the one table the reader and writer use.
#pragma once

#include <string>
#include <vector>

namespace covsim {

/// Every accepted key path (`obstacles.*.radius` for a list element's field; the `_deg`
/// spellings of angles included).
std::vector<std::string> scene_key_paths();

/// docs/scene-reference.md: every key with its type, default, range, unit and meaning.
std::string scene_reference_markdown();

/// A valid scene file that sets every key to its default (example values where a key has
/// none), for `covsim defaults`.
std::string default_scene_yaml();

}  // namespace covsim
