// Shared helpers for --explain pictures: false-colour maps of per-pixel quantities.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vsd/frame.hpp"

namespace vsd {

// A perceptual heat-map colour for t in [0, 1] (dark blue through red to pale yellow).
Rgba8 heat_color(double t);

// Writes a heat map of non-negative per-pixel counts (0 = black), scaled so `max_value` is the
// hottest colour, with a colour bar along the bottom rows from 0 (left) to max_value (right).
void write_heatmap_png(const std::string& path, int width, int height,
                       const std::vector<uint32_t>& counts, uint32_t max_value);

// Writes a grey picture of per-pixel values (near = white), normalised over the finite values
// present; non-finite values (background) are drawn dark blue.
void write_gray_png(const std::string& path, int width, int height,
                    const std::vector<double>& values);

}  // namespace vsd
