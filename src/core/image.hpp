// Images as plain data: what the renderer reads back, the heatmaps colour and the frame
// writers encode. No OpenCV here; io converts at its boundary.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace covsim {

/// width x height pixels of `Channels` interleaved values, rows top to bottom, tightly packed:
/// a well-formed image holds value_count() values. A pointer to one is the non-owning view.
template <class T, int Channels>
struct Image {
  static constexpr int channels = Channels;
  int width = 0;
  int height = 0;
  std::vector<T> pixels;

  std::size_t value_count() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
           static_cast<std::size_t>(Channels);
  }
};

/// 8-bit colour in OpenCV's order: blue, green, red.
using BgrImage = Image<std::uint8_t, 3>;
/// Distance along a camera's optical axis in metres; 0 where nothing was seen.
using DepthImage = Image<float, 1>;
/// Depth in millimetres, as a 16-bit depth PNG holds it; 0 where nothing was seen.
using DepthMmImage = Image<std::uint16_t, 1>;
/// Which body each pixel shows (see body_id in core/camera.hpp); 0 where no body was seen.
using IdImage = Image<std::uint32_t, 1>;

}  // namespace covsim
