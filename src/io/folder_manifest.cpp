#include "covsim/io/folder_manifest.hpp"

#include <algorithm>
#include <charconv>
#include <map>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace fs = std::filesystem;

namespace covsim {
namespace {

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// Entries below `dir` in path order; links are entries, never followed.
struct Walked {
  std::string path;
  fs::file_type type;
  std::uintmax_t size;
};

std::vector<Walked> walk(const fs::path& dir, const std::string& skip) {
  std::vector<Walked> out;
  std::error_code ec;
  fs::recursive_directory_iterator it(dir, fs::directory_options::none, ec);
  if (ec) throw std::runtime_error("cannot read " + quoted(dir.string()) + ": " + ec.message());
  for (const fs::recursive_directory_iterator end; it != end; it.increment(ec)) {
    if (ec) throw std::runtime_error("cannot read " + quoted(dir.string()) + ": " + ec.message());
    const fs::path rel = it->path().lexically_relative(dir);
    const std::string name = rel.generic_string();
    if (name == skip) continue;
    const fs::file_status st = it->symlink_status(ec);
    if (ec)
      throw std::runtime_error("cannot examine " + quoted(it->path().string()) + ": " +
                               ec.message());
    std::uintmax_t size = 0;
    if (st.type() == fs::file_type::regular) {
      size = it->file_size(ec);
      if (ec)
        throw std::runtime_error("cannot examine " + quoted(it->path().string()) + ": " +
                                 ec.message());
    }
    out.push_back({name, st.type(), size});
  }
  std::sort(out.begin(), out.end(),
            [](const Walked& a, const Walked& b) { return a.path < b.path; });
  return out;
}

const char* kind_word(fs::file_type t) {
  switch (t) {
    case fs::file_type::regular:
      return "a file";
    case fs::file_type::directory:
      return "a folder";
    case fs::file_type::symlink:
      return "a symbolic link";
    default:
      return "a device, pipe or socket";
  }
}

}  // namespace

Manifest scan_folder(const fs::path& dir, const std::string& skip) {
  Manifest m;
  for (const Walked& w : walk(dir, skip)) {
    if (w.type != fs::file_type::regular && w.type != fs::file_type::directory)
      throw std::runtime_error(quoted((dir / w.path).string()) + " is " + kind_word(w.type) +
                               ", which covsim does not write");
    if (w.path.find('\n') != std::string::npos)
      throw std::runtime_error("a file name below " + quoted(dir.string()) + " holds a line break");
    m.push_back({w.path, w.type == fs::file_type::directory, w.size});
  }
  return m;
}

std::string manifest_lines(const Manifest& m) {
  std::string s = "files: " + std::to_string(m.size()) + "\n";
  for (const ManifestEntry& e : m)
    s += std::string(e.folder ? "d " : "f ") + std::to_string(e.size) + " " + e.path + "\n";
  return s;
}

std::optional<Manifest> parse_manifest(const std::string& text) {
  const std::size_t at = text.find("\nfiles: ");
  if (at == std::string::npos) return std::nullopt;
  std::istringstream in(text.substr(at + 1));
  std::string line;
  std::getline(in, line);
  std::size_t count = 0;
  const char* first = line.data() + 7;
  const char* last = line.data() + line.size();
  if (auto [p, err] = std::from_chars(first, last, count); err != std::errc() || p != last)
    return std::nullopt;
  Manifest m;
  while (std::getline(in, line)) {
    if (line.size() < 5 || (line[0] != 'f' && line[0] != 'd') || line[1] != ' ')
      return std::nullopt;
    const std::size_t space = line.find(' ', 2);
    if (space == std::string::npos || space + 1 >= line.size()) return std::nullopt;
    ManifestEntry e;
    e.folder = line[0] == 'd';
    const char* b = line.data() + 2;
    const char* s = line.data() + space;
    if (auto [p, err] = std::from_chars(b, s, e.size); err != std::errc() || p != s)
      return std::nullopt;
    e.path = line.substr(space + 1);
    // A listed path may not climb out of its folder or be absolute.
    const fs::path p(e.path);
    if (p.is_absolute()) return std::nullopt;
    for (const fs::path& part : p) {
      if (part == ".." || part == "." || part.empty()) return std::nullopt;
    }
    if (!m.empty() && !(m.back().path < e.path)) return std::nullopt;
    m.push_back(std::move(e));
  }
  if (m.size() != count) return std::nullopt;
  return m;
}

FolderMismatch compare_folder(const fs::path& dir, const Manifest& m, const std::string& marker) {
  const std::vector<Walked> found = walk(dir, marker);
  std::map<std::string, const Walked*> by_path;
  for (const Walked& w : found) by_path.emplace(w.path, &w);
  using K = FolderMismatch::Kind;
  for (const ManifestEntry& e : m) {
    const auto it = by_path.find(e.path);
    if (it == by_path.end())
      return {K::damaged, e.path, quoted(e.path) + ", which its marker lists, is missing"};
    const Walked& w = *it->second;
    const fs::file_type want = e.folder ? fs::file_type::directory : fs::file_type::regular;
    if (w.type != want)
      return {
          K::damaged, e.path,
          quoted(e.path) + " is " + kind_word(w.type) + ", its marker lists " + kind_word(want)};
    if (!e.folder && w.size != e.size)
      return {K::damaged, e.path,
              quoted(e.path) + " has " + std::to_string(w.size) + " bytes, its marker lists " +
                  std::to_string(e.size) + " (changed since covsim wrote it)"};
  }
  std::map<std::string, bool> listed;
  for (const ManifestEntry& e : m) listed.emplace(e.path, true);
  for (const Walked& w : found) {
    if (listed.count(w.path) == 0)
      return {K::foreign, w.path,
              quoted(w.path) + " (" + kind_word(w.type) + "), which covsim did not write"};
  }
  return {};
}

void remove_listed(const fs::path& dir, const Manifest& m, const std::string& marker) {
  // Deepest first, so that each folder is empty when its turn comes.
  std::vector<const ManifestEntry*> order;
  for (const ManifestEntry& e : m) order.push_back(&e);
  std::sort(order.begin(), order.end(),
            [](const ManifestEntry* a, const ManifestEntry* b) { return a->path > b->path; });
  auto remove_one = [](const fs::path& p) {
    std::error_code ec;
    // fs::remove takes a link itself, never what it points to, and only an empty folder.
    fs::remove(p, ec);
    if (ec) throw std::runtime_error("cannot remove " + quoted(p.string()) + ": " + ec.message());
  };
  for (const ManifestEntry* e : order) {
    if (!e->folder) remove_one(dir / e->path);
  }
  for (const ManifestEntry* e : order) {
    if (e->folder) remove_one(dir / e->path);
  }
  remove_one(dir / marker);
  remove_one(dir);
}

}  // namespace covsim
