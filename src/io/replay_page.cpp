#include "covsim/io/replay_page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "covsim/io/coverage_keyframes.hpp"
#include "covsim/io/replay_html.hpp"
#include "covsim/io/scene.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ReplayInputError(quoted(file) + ": missing or unreadable");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A CSV log of covsim's (no quoted fields), its columns found by name.
class Csv {
 public:
  explicit Csv(const fs::path& file) : file_(file) {
    std::istringstream in(read_text(file));
    std::string line;
    if (!std::getline(in, line)) throw ReplayInputError(quoted(file) + ": empty");
    header_ = split(line);
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      rows_.push_back(split(line));
      if (rows_.back().size() != header_.size()) {
        throw ReplayInputError(quoted(file) + " line " + std::to_string(rows_.size() + 1) + ": " +
                               std::to_string(rows_.back().size()) + " fields, not " +
                               std::to_string(header_.size()));
      }
    }
  }
  std::size_t rows() const { return rows_.size(); }
  std::size_t column(const std::string& name) const {
    const auto it = std::find(header_.begin(), header_.end(), name);
    if (it == header_.end()) throw ReplayInputError(quoted(file_) + ": no column '" + name + "'");
    return static_cast<std::size_t>(it - header_.begin());
  }
  const std::string& text(std::size_t row, std::size_t col) const { return rows_[row][col]; }
  // An empty field is no value (a pair distance with one robot): NaN, written as null.
  double number(std::size_t row, std::size_t col) const {
    const std::string& s = rows_[row][col];
    if (s.empty()) return std::nan("");
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size()) {
      throw ReplayInputError(quoted(file_) + " line " + std::to_string(row + 2) + ": '" + s +
                             "' in column '" + header_[col] + "' is not a number");
    }
    return v;
  }

 private:
  static std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out(1);
    for (char c : line) {
      if (c == ',') {
        out.emplace_back();
      } else if (c != '\r') {
        out.back() += c;
      }
    }
    return out;
  }
  fs::path file_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// Numbers as short as the page needs them: `decimals` places, trailing zeros dropped.
std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "null";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s == "-0" ? "0" : s;
}
std::string significant(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// A JSON array of a column's values, each written by `format`.
template <class F>
std::string array(const std::vector<double>& v, F format) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + format(v[i]);
  return s + "]";
}

// Names as small indices into a list of them (modes, cuts repeat on every row).
struct Names {
  std::map<std::string, int> index;
  std::vector<std::string> list;
  int of(const std::string& s) {
    const auto [it, added] = index.emplace(s, static_cast<int>(list.size()));
    if (added) list.push_back(s);
    return it->second;
  }
};

std::string base64(const std::vector<std::uint8_t>& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t(bytes[i]) << 16) |
                            (i + 1 < bytes.size() ? std::uint32_t(bytes[i + 1]) << 8 : 0) |
                            (i + 2 < bytes.size() ? std::uint32_t(bytes[i + 2]) : 0);
    out += k[(n >> 18) & 63];
    out += k[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? k[n & 63] : '=';
  }
  return out;
}

// The keyframes' uint8 rows from covsim's own .npy (version 1.0, C order).
std::vector<std::vector<std::uint8_t>> read_keyframes(const fs::path& file, std::size_t cells) {
  const std::string s = read_text(file);
  const auto bad = [&](const std::string& why) {
    return ReplayInputError(quoted(file) + ": " + why);
  };
  if (s.size() < 10 || s.compare(0, 6, "\x93NUMPY") != 0) throw bad("not a .npy file");
  const std::size_t header_len = static_cast<unsigned char>(s[8]) |
                                 (static_cast<std::size_t>(static_cast<unsigned char>(s[9])) << 8);
  if (s.size() < 10 + header_len) throw bad("truncated header");
  const std::string header = s.substr(10, header_len);
  if (header.find("'|u1'") == std::string::npos) throw bad("not uint8");
  const std::size_t data = 10 + header_len;
  if ((s.size() - data) % cells != 0 || s.size() == data) {
    throw bad(std::to_string(s.size() - data) + " bytes of data, not a whole number of " +
              std::to_string(cells) + "-cell keyframes");
  }
  std::vector<std::vector<std::uint8_t>> frames;
  for (std::size_t at = data; at < s.size(); at += cells) {
    frames.emplace_back(s.begin() + static_cast<std::ptrdiff_t>(at),
                        s.begin() + static_cast<std::ptrdiff_t>(at + cells));
  }
  return frames;
}

// Each keyframe as the runs (count 1..255, value) of its difference (XOR) from the one before:
// between seconds most of the map stays as it was, so the runs are long.
std::vector<std::uint8_t> encode_keyframes(const std::vector<std::vector<std::uint8_t>>& frames) {
  std::vector<std::uint8_t> out;
  std::vector<std::uint8_t> previous(frames.empty() ? 0 : frames[0].size(), 0);
  for (const auto& f : frames) {
    std::size_t i = 0;
    while (i < f.size()) {
      const std::uint8_t v = f[i] ^ previous[i];
      std::size_t n = 1;
      while (i + n < f.size() && n < 255 && (f[i + n] ^ previous[i + n]) == v) ++n;
      out.push_back(static_cast<std::uint8_t>(n));
      out.push_back(v);
      i += n;
    }
    previous = f;
  }
  return out;
}

std::string keyframes_json(const fs::path& run) {
  const fs::path index_file = run / kKeyframesIndexFile;
  nlohmann::json index;
  try {
    index = nlohmann::json::parse(read_text(index_file));
  } catch (const nlohmann::json::exception& e) {
    throw ReplayInputError(quoted(index_file) + ": " + e.what());
  }
  try {
    const int nx = index.at("nx").get<int>();
    const int ny = index.at("ny").get<int>();
    const std::vector<double> times = index.at("times").get<std::vector<double>>();
    if (nx <= 0 || ny <= 0) throw ReplayInputError(quoted(index_file) + ": nx, ny not positive");
    const auto frames = read_keyframes(run / kKeyframesFile, static_cast<std::size_t>(nx) * ny);
    if (frames.size() != times.size()) {
      throw ReplayInputError(quoted(run / kKeyframesFile) + ": " + std::to_string(frames.size()) +
                             " keyframes, but " + std::to_string(times.size()) + " times in " +
                             quoted(index_file));
    }
    return "{\"nx\":" + std::to_string(nx) + ",\"ny\":" + std::to_string(ny) +
           ",\"x0\":" + significant(index.at("xmin").get<double>()) +
           ",\"y0\":" + significant(index.at("ymin").get<double>()) +
           ",\"h\":" + significant(index.at("cell_size").get<double>()) +
           ",\"top\":" + std::to_string(index.at("top").get<int>()) +
           ",\"t\":" + array(times, [](double v) { return fixed(v, 3); }) + ",\"rle\":\"" +
           base64(encode_keyframes(frames)) + "\"}";
  } catch (const nlohmann::json::exception& e) {
    throw ReplayInputError(quoted(index_file) + ": " + e.what());
  }
}

std::string scene_json(const fs::path& run, const std::vector<Eigen::Vector3f>& colours,
                       std::size_t robots) {
  const fs::path file = run / "scene.yaml";
  if (!fs::is_regular_file(file)) throw ReplayInputError(quoted(file) + ": missing");
  Scene s;
  try {
    s = load_scene(file.string());
  } catch (const std::exception& e) {
    throw ReplayInputError(quoted(file) + ": " + e.what());
  }
  if (s.robots.size() != robots) {
    throw ReplayInputError(quoted(file) + ": " + std::to_string(s.robots.size()) +
                           " robots, but timeseries.csv logs " + std::to_string(robots));
  }
  std::string obstacles = "[";
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    obstacles += (i ? ",[" : "[") + significant(o.centre.x()) + "," + significant(o.centre.y()) +
                 "," + significant(o.radius) + "]";
  }
  std::string palette = "[";
  for (std::size_t i = 0; i < robots; ++i) {
    const Eigen::Vector3f& c = colours[i % colours.size()];
    palette += std::string(i ? "," : "") + "[" + std::to_string(std::lround(c.x() * 255)) + "," +
               std::to_string(std::lround(c.y() * 255)) + "," +
               std::to_string(std::lround(c.z() * 255)) + "]";
  }
  return "\"name\":" + nlohmann::json(s.name).dump() + ",\"domain\":[" +
         significant(s.domain.xmin) + "," + significant(s.domain.ymin) + "," +
         significant(s.domain.xmax) + "," + significant(s.domain.ymax) +
         "],\"obstacles\":" + obstacles + "],\"R\":" + significant(s.sensing.R) +
         ",\"alpha\":" + significant(s.sensing.alpha) +
         ",\"disk\":" + (s.sensing.shape == FootprintShape::disk ? "true" : "false") +
         ",\"r\":" + significant(s.avoidance.r) +
         ",\"body\":" + significant(s.profile.body_radius) + ",\"colours\":" + palette + "]";
}

}  // namespace

std::string replay_page(const fs::path& run, const std::vector<Eigen::Vector3f>& colours) {
  const Csv ts(run / "timeseries.csv");
  const std::size_t ct = ts.column("t"), cr = ts.column("robot");
  std::size_t robots = 0;
  for (std::size_t i = 0; i < ts.rows(); ++i) {
    const double r = ts.number(i, cr);
    if (!(r >= 0) || r != std::floor(r)) {
      throw ReplayInputError(quoted(run / "timeseries.csv") + " line " + std::to_string(i + 2) +
                             ": robot '" + ts.text(i, cr) + "' is no index");
    }
    robots = std::max(robots, static_cast<std::size_t>(r) + 1);
  }
  if (robots == 0 || ts.rows() % robots != 0) {
    throw ReplayInputError(quoted(run / "timeseries.csv") + ": " + std::to_string(ts.rows()) +
                           " rows are not one per robot at each time");
  }
  const char* numeric[] = {"x", "y", "theta", "u", "omega", "e", "law_u", "law_omega"};
  const int decimals[] = {3, 3, 3, 3, 3, -1, 3, 3};
  Names modes, cuts;
  std::vector<double> times;
  std::string per_robot = "[";
  for (std::size_t r = 0; r < robots; ++r) {
    per_robot += r ? ",{" : "{";
    for (std::size_t k = 0; k < std::size(numeric); ++k) {
      const std::size_t c = ts.column(numeric[k]);
      std::vector<double> v;
      for (std::size_t i = r; i < ts.rows(); i += robots) v.push_back(ts.number(i, c));
      per_robot += (k ? ",\"" : "\"") + std::string(numeric[k]) + "\":" +
                   (decimals[k] < 0 ? array(v, significant)
                                    : array(v, [&](double x) { return fixed(x, decimals[k]); }));
    }
    std::vector<double> mode, cut;
    for (std::size_t i = r; i < ts.rows(); i += robots) {
      if (ts.number(i, cr) != static_cast<double>(r)) {
        throw ReplayInputError(quoted(run / "timeseries.csv") + " line " + std::to_string(i + 2) +
                               ": robot " + ts.text(i, cr) + " where robot " + std::to_string(r) +
                               " was due");
      }
      mode.push_back(modes.of(ts.text(i, ts.column("mode"))));
      cut.push_back(cuts.of(ts.text(i, ts.column("cuts"))));
      if (r == 0) times.push_back(ts.number(i, ct));
    }
    const auto integer = [](double v) { return fixed(v, 0); };
    per_robot += ",\"mode\":" + array(mode, integer) + ",\"cuts\":" + array(cut, integer) + "}";
  }
  per_robot += "]";

  const Csv global(run / "global.csv");
  std::string plots = "{";
  const char* series[][2] = {
      {"t", "t"}, {"E", "E"}, {"pair", "min_pair_distance"}, {"clear", "min_obstacle_clearance"}};
  for (std::size_t k = 0; k < std::size(series); ++k) {
    const std::size_t c = global.column(series[k][1]);
    std::vector<double> v;
    for (std::size_t i = 0; i < global.rows(); ++i) v.push_back(global.number(i, c));
    plots += (k ? ",\"" : "\"") + std::string(series[k][0]) + "\":" +
             (k == 0 ? array(v, [](double x) { return fixed(x, 3); }) : array(v, significant));
  }
  plots += "}";

  const Csv ev(run / "events.csv");
  std::string events = "[";
  for (std::size_t i = 0; i < ev.rows(); ++i) {
    events +=
        std::string(i ? "," : "") + "[" + fixed(ev.number(i, ev.column("t")), 3) + "," +
        nlohmann::json(ev.text(i, ev.column("kind"))).dump() + "," +
        (ev.text(i, ev.column("robot")).empty() ? "null"
                                                : fixed(ev.number(i, ev.column("robot")), 0)) +
        "," + fixed(ev.number(i, ev.column("x")), 3) + "," +
        fixed(ev.number(i, ev.column("y")), 3) + "]";
  }
  events += "]";

  std::string data = "{" + scene_json(run, colours, robots) +
                     ",\"t\":" + array(times, [](double v) { return fixed(v, 3); }) +
                     ",\"robots\":" + per_robot +
                     ",\"modes\":" + nlohmann::json(modes.list).dump() +
                     ",\"cuts\":" + nlohmann::json(cuts.list).dump() + ",\"global\":" + plots +
                     ",\"events\":" + events + ",\"keyframes\":" + keyframes_json(run) + "}";
  // Inside <script>, "</" could close it early; JSON allows the slash escaped.
  std::string safe;
  safe.reserve(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    safe += data[i];
    if (data[i] == '<' && i + 1 < data.size() && data[i + 1] == '/') safe += '\\';
  }
  return replay_html_head() + safe + replay_html_tail();
}

}  // namespace covsim
