// 2D arrays as NumPy .npy files (format version 1.0: little-endian, C order), which
// numpy.load reads without covsim, and the coverage maps written as such arrays beside their
// heatmap PNGs. Each file is written whole (a temporary sibling renamed into place).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "covsim/core/coverage_map.hpp"

namespace covsim {

/// The .npy header of a rows x cols C-order array of `descr` ("<f8", "<f4", "|u1"): the magic
/// "\x93NUMPY", version 1.0, the little-endian header length, and the dict padded with spaces
/// and a final '\n' so that the data starts at a multiple of 64 bytes.
std::string npy_header(const std::string& descr, std::size_t rows, std::size_t cols);

/// Writes `values` (row-major, rows * cols of them) as a rows x cols array: float64, float32
/// or uint8. Throws std::invalid_argument when values.size() != rows * cols, std::runtime_error
/// naming the file when it cannot be written.
void write_npy(const std::filesystem::path& file, const std::vector<double>& values,
               std::size_t rows, std::size_t cols);
void write_npy(const std::filesystem::path& file, const std::vector<float>& values,
               std::size_t rows, std::size_t cols);
void write_npy(const std::filesystem::path& file, const std::vector<std::uint8_t>& values,
               std::size_t rows, std::size_t cols);

/// Writes the values `q` of grid `g` (one per cell, g.index order) as an ny x nx float32
/// array in the grid's own order: element [iy, ix] is cell (ix, iy), row 0 the cells at
/// y = ymin (the bottom row; the PNG shows it last). Throws std::invalid_argument when q does
/// not hold nx * ny values.
void write_coverage_npy(const std::filesystem::path& file, const Grid& g,
                        const std::vector<float>& q);

/// The file names write_coverage_grid writes in its folder.
inline constexpr char kCoverageGridFile[] = "heatmap_grid.json";
inline constexpr char kCoverageMaskFile[] = "heatmap_mask.npy";

/// Writes, in `dir`, what the coverage arrays need to be placed in the world: kCoverageGridFile
/// (xmin, ymin, xmax, ymax, cell size h in m, nx, ny, c_star, the row order, and the centre of
/// element [iy, ix]: (xmin + (ix + 0.5) h, ymin + (iy + 0.5) h)) and kCoverageMaskFile (uint8,
/// ny x nx, 1 for cells of D, 0 for obstacle cells).
void write_coverage_grid(const std::filesystem::path& dir, const Grid& g,
                         const std::vector<std::uint8_t>& mask, double c_star);

}  // namespace covsim
