// Fuzz target of the scene loader. The input is scene YAML; each line `#set PATH=VALUE` (a YAML
// comment, so seeds stay valid scenes) is also applied as an override, as `covsim run --set`
// does. SceneError is the loader's answer to bad input; anything else that escapes, a crash,
// a hang or a sanitizer report is a finding. A scene that loads must survive the round trip
// scene_to_yaml -> load_scene_text unchanged (but for comments: a placed scene's says so).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "covsim/io/scene.hpp"

namespace {

// In the source tree's scenes/, so that relative mesh paths resolve as for a shipped scene.
const char* const kOrigin = COVSIM_SOURCE_DIR "/scenes/fuzz.yaml";

std::vector<covsim::Override> overrides_in(const std::string& text) {
  static const std::string kTag = "#set ";
  std::vector<covsim::Override> out;
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    if (text.compare(pos, kTag.size(), kTag) == 0)
      out.push_back(
          covsim::parse_override(text.substr(pos + kTag.size(), end - pos - kTag.size())));
    pos = end + 1;
  }
  return out;
}

std::string without_comments(const std::string& yaml) {
  std::string out;
  for (std::size_t pos = 0; pos < yaml.size();) {
    std::size_t end = yaml.find('\n', pos);
    end = end == std::string::npos ? yaml.size() : end + 1;
    if (yaml[pos] != '#') out.append(yaml, pos, end - pos);
    pos = end;
  }
  return out;
}

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "scene_fuzz: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string resolved;
  try {
    resolved = covsim::scene_to_yaml(covsim::load_scene_text(text, kOrigin, overrides_in(text)));
  } catch (const covsim::SceneError&) {
    return 0;
  }
  std::string again;
  try {
    again = covsim::scene_to_yaml(covsim::load_scene_text(resolved, kOrigin));
  } catch (const covsim::SceneError& e) {
    finding("the resolved scene does not load back", std::string(e.what()) + "\n" + resolved);
  }
  if (without_comments(again) != without_comments(resolved))
    finding("the round trip changes the scene", resolved + "---\n" + again);
  return 0;
}
