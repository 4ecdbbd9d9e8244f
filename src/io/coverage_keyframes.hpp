// The coverage map Q once every simulated second, coarse and quantised, for covsim replay: a
// run records them (outputs.replay) so that the page shows the map the run had, not one
// recomputed from the logged poses, which are sampled too rarely to integrate Q again.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "covsim/core/coverage_map.hpp"

namespace covsim {

/// Cells of the map per keyframe cell along x and y: 4, or more where that keeps a keyframe
/// within kKeyframeCells cells a side, so that a large map's run holds no more than ~26 kB of
/// keyframes a simulated second.
int keyframe_block(const Grid& g);
inline constexpr int kKeyframeCells = 160;
/// A keyframe cell holds min(Q, c*) / c* of its worst cell of D as 0 .. kKeyframeTop, the top
/// level only when every cell of the block is covered (Q >= c*); kKeyframeOutside where the
/// block holds no cell of D.
inline constexpr int kKeyframeTop = 15;
inline constexpr std::uint8_t kKeyframeOutside = 255;

/// The files coverage keyframes are written to in a run folder.
inline constexpr char kKeyframesFile[] = "coverage_keyframes.npy";
inline constexpr char kKeyframesIndexFile[] = "coverage_keyframes.json";

/// The keyframe grid of `g`: ceil(nx / block) x ceil(ny / block) cells.
int keyframe_nx(const Grid& g);
int keyframe_ny(const Grid& g);

/// The keyframe of the values `q` of grid `g` (g.index order) with `mask` (1 for cells of D):
/// keyframe_ny x keyframe_nx levels, row 0 at y = ymin.
std::vector<std::uint8_t> coverage_keyframe(const Grid& g, const std::vector<float>& q,
                                            const std::vector<std::uint8_t>& mask, double c_star);

/// Writes the keyframes (one per time, each coverage_keyframe's size) to `dir`: kKeyframesFile,
/// uint8, one row per time, and kKeyframesIndexFile with the times and the grid they are on.
void write_coverage_keyframes(const std::filesystem::path& dir, const Grid& g,
                              const std::vector<double>& times,
                              const std::vector<std::vector<std::uint8_t>>& frames);

}  // namespace covsim
