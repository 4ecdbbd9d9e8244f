// The replay page's markup, style and script (io/replay_page.hpp): the page is
// replay_html_head() + the run's data as one JSON object + replay_html_tail().
#pragma once

#include <string>

namespace covsim {

const std::string& replay_html_head();
const std::string& replay_html_tail();

}  // namespace covsim
