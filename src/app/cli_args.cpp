#include "app/cli_args.hpp"

#include <algorithm>
#include <charconv>

namespace covsim {

std::string need_value(const std::vector<std::string>& args, std::size_t& i) {
  if (i + 1 >= args.size()) throw UsageError("option " + args[i] + " needs a value");
  return args[++i];
}

int parse_int(const std::string& opt, const std::string& v, int min, int max) {
  int x = 0;
  const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec != std::errc() || p != v.data() + v.size() || x < min || x > max) {
    throw UsageError("option " + opt + ": '" + v + "' is not an integer in [" +
                     std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return x;
}

std::vector<std::string> split_equals(const std::vector<std::string>& args,
                                      const std::vector<std::string>& valued) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    const std::size_t eq = a.find('=');
    if (a.rfind("--", 0) != 0 || eq == std::string::npos) {
      out.push_back(a);
      continue;
    }
    const std::string name = a.substr(0, eq);
    if (std::find(valued.begin(), valued.end(), name) == valued.end()) {
      throw UsageError("option " + name + " takes no value (got '" + a + "')");
    }
    out.push_back(name);
    out.push_back(a.substr(eq + 1));
  }
  return out;
}

}  // namespace covsim
