#include "covsim/io/process_identity.hpp"

#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>

namespace covsim {

const std::string& host_word() {
  static const std::string word = [] {
    char buf[256] = {};
    if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return std::string("host");
    std::string w(buf);
    for (char& c : w) {
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    }
    return w;
  }();
  return word;
}

bool process_gone(long pid) {
  return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

}  // namespace covsim
