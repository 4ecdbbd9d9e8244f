#include "covsim/io/coverage_keyframes.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "covsim/io/npy.hpp"
#include "covsim/io/output_dir.hpp"

namespace covsim {

int keyframe_block(const Grid& g) {
  return std::max(4, (std::max(g.nx, g.ny) + kKeyframeCells - 1) / kKeyframeCells);
}
int keyframe_nx(const Grid& g) { return (g.nx + keyframe_block(g) - 1) / keyframe_block(g); }
int keyframe_ny(const Grid& g) { return (g.ny + keyframe_block(g) - 1) / keyframe_block(g); }

std::vector<std::uint8_t> coverage_keyframe(const Grid& g, const std::vector<float>& q,
                                            const std::vector<std::uint8_t>& mask, double c_star) {
  const int kx = keyframe_nx(g);
  const int ky = keyframe_ny(g);
  const int b = keyframe_block(g);
  std::vector<std::uint8_t> out(static_cast<std::size_t>(kx) * ky, kKeyframeOutside);
  for (int by = 0; by < ky; ++by) {
    for (int bx = 0; bx < kx; ++bx) {
      // The block's worst cell: the top level then says the whole block is covered.
      double worst = 2.0;
      for (int iy = by * b; iy < std::min(g.ny, (by + 1) * b); ++iy) {
        for (int ix = bx * b; ix < std::min(g.nx, (bx + 1) * b); ++ix) {
          const std::size_t k = g.index(ix, iy);
          if (mask[k] == 0) continue;
          worst = std::min(worst, std::clamp(q[k] / c_star, 0.0, 1.0));
        }
      }
      if (worst > 1.0) continue;
      const int level = worst >= 1.0
                            ? kKeyframeTop
                            : std::min(kKeyframeTop - 1, static_cast<int>(worst * kKeyframeTop));
      out[static_cast<std::size_t>(by) * kx + bx] = static_cast<std::uint8_t>(level);
    }
  }
  return out;
}

void write_coverage_keyframes(const std::filesystem::path& dir, const Grid& g,
                              const std::vector<double>& times,
                              const std::vector<std::vector<std::uint8_t>>& frames) {
  const std::size_t cells = static_cast<std::size_t>(keyframe_nx(g)) * keyframe_ny(g);
  if (times.size() != frames.size()) {
    throw std::invalid_argument("coverage keyframes: times and frames differ in number");
  }
  std::vector<std::uint8_t> all;
  all.reserve(cells * frames.size());
  for (const auto& f : frames) {
    if (f.size() != cells) throw std::invalid_argument("coverage keyframe of the wrong size");
    all.insert(all.end(), f.begin(), f.end());
  }
  write_npy(dir / kKeyframesFile, all, frames.size(), cells);
  const nlohmann::json index = {
      {"arrays", std::string(kKeyframesFile) +
                     ": uint8, one row per time, each a keyframe ny x nx (row 0 at y = ymin)"},
      {"levels", "min(Q, c*) / c* of the block's worst cell of D, 0 .. " +
                     std::to_string(kKeyframeTop) + " (all covered); 255 no cell of D"},
      {"block", keyframe_block(g)},
      {"xmin", g.xmin},
      {"ymin", g.ymin},
      {"cell_size", g.h * keyframe_block(g)},
      {"nx", keyframe_nx(g)},
      {"ny", keyframe_ny(g)},
      {"top", kKeyframeTop},
      {"times", times}};
  write_file_atomic(dir / kKeyframesIndexFile, index.dump(1) + "\n");
}

}  // namespace covsim
