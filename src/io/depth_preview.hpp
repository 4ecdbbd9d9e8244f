// A depth image as a picture to look at: metres through a perceptual colour map with a legend
// in metres, beside the 16-bit depth PNGs that hold the numbers. OpenCV stays inside
// depth_preview.cpp.
#pragma once

#include "covsim/core/image.hpp"

namespace covsim {

/// Rows of the legend strip depth_preview appends below the image.
inline constexpr int kDepthLegendHeight = 30;

/// Draws `depth` (m along the optical axis, 0 where nothing was seen) into `out`: depth.width
/// x (depth.height + kDepthLegendHeight). Depths in (0, max_m] through OpenCV's VIRIDIS map,
/// near bright yellow to far dark purple (so lightness falls with distance, and black, where
/// nothing was seen or the depth is NaN, reads as beyond the farthest); depths past max_m take
/// the far colour. Below the image a strip on dark grey: a colour bar from 0 m (left) to max_m
/// (right) and ticks labelled in metres at 1, 2 or 5 times a power of ten. Throws
/// std::invalid_argument on an empty image, pixels that do not match its size, or max_m not
/// positive and finite.
void depth_preview(const DepthImage& depth, double max_m, BgrImage& out);

}  // namespace covsim
