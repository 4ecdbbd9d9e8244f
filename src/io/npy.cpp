#include "covsim/io/npy.hpp"

#include <cstring>
#include <stdexcept>
#include <utility>

#include "covsim/io/output_dir.hpp"
#include "covsim/io/run_log.hpp"

namespace covsim {
namespace {

constexpr std::size_t kAlign = 64;  // numpy aligns the data to 64 bytes

bool host_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// The values' bytes, least significant first whatever the host's order.
template <typename T>
void append_little_endian(std::string& out, const std::vector<T>& values) {
  const std::size_t at = out.size();
  out.resize(at + values.size() * sizeof(T));
  if (values.empty()) return;
  std::memcpy(&out[at], values.data(), values.size() * sizeof(T));
  if (sizeof(T) == 1 || host_little_endian()) return;
  for (std::size_t i = 0; i < values.size(); ++i) {
    char* v = &out[at + i * sizeof(T)];
    for (std::size_t b = 0; b < sizeof(T) / 2; ++b) std::swap(v[b], v[sizeof(T) - 1 - b]);
  }
}

template <typename T>
void write_array(const std::filesystem::path& file, const char* descr, const std::vector<T>& values,
                 std::size_t rows, std::size_t cols) {
  if (values.size() != rows * cols) {
    throw std::invalid_argument("cannot write '" + file.string() +
                                "': " + std::to_string(values.size()) + " values for a " +
                                std::to_string(rows) + " x " + std::to_string(cols) + " array");
  }
  std::string bytes = npy_header(descr, rows, cols);
  append_little_endian(bytes, values);
  write_file_atomic(file, bytes);
}

}  // namespace

std::string npy_header(const std::string& descr, std::size_t rows, std::size_t cols) {
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (" +
                     std::to_string(rows) + ", " + std::to_string(cols) + "), }";
  const std::size_t prefix = 10;  // magic (6), version (2), header length (2)
  const std::size_t total = (prefix + dict.size() + 1 + kAlign - 1) / kAlign * kAlign;
  dict.append(total - prefix - dict.size() - 1, ' ');
  dict += '\n';
  const std::size_t len = dict.size();
  std::string h = "\x93NUMPY";
  h += static_cast<char>(1);
  h += static_cast<char>(0);
  h += static_cast<char>(len & 0xff);
  h += static_cast<char>((len >> 8) & 0xff);
  return h + dict;
}

void write_npy(const std::filesystem::path& file, const std::vector<double>& values,
               std::size_t rows, std::size_t cols) {
  write_array(file, "<f8", values, rows, cols);
}

void write_npy(const std::filesystem::path& file, const std::vector<float>& values,
               std::size_t rows, std::size_t cols) {
  write_array(file, "<f4", values, rows, cols);
}

void write_npy(const std::filesystem::path& file, const std::vector<std::uint8_t>& values,
               std::size_t rows, std::size_t cols) {
  write_array(file, "|u1", values, rows, cols);
}

void write_coverage_npy(const std::filesystem::path& file, const Grid& g,
                        const std::vector<float>& q) {
  write_npy(file, q, static_cast<std::size_t>(g.ny), static_cast<std::size_t>(g.nx));
}

void write_coverage_grid(const std::filesystem::path& dir, const Grid& g,
                         const std::vector<std::uint8_t>& mask, double c_star) {
  write_npy(dir / kCoverageMaskFile, mask, static_cast<std::size_t>(g.ny),
            static_cast<std::size_t>(g.nx));
  JsonObject j;
  j.add("arrays", "heatmap_*.npy and robot_*_final.npy: Q, float32, shape (ny, nx)");
  j.add("row_order",
        "element [iy, ix] is cell (ix, iy); row 0 is y = ymin (the PNG's bottom row): "
        "matplotlib imshow(a, origin='lower', extent=(xmin, xmax, ymin, ymax))");
  j.add("cell_centre", "(xmin + (ix + 0.5) * cell_size, ymin + (iy + 0.5) * cell_size)");
  j.add("xmin", g.xmin);
  j.add("ymin", g.ymin);
  j.add("xmax", g.xmin + g.nx * g.h);
  j.add("ymax", g.ymin + g.ny * g.h);
  j.add("cell_size", g.h);
  j.add("nx", g.nx);
  j.add("ny", g.ny);
  j.add("c_star", c_star);
  j.add("mask", std::string(kCoverageMaskFile) + ": uint8, 1 for cells of D, 0 for obstacle cells");
  write_file_atomic(dir / kCoverageGridFile, j.dump() + "\n");
}

}  // namespace covsim
