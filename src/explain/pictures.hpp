// False-colour --explain pictures of per-pixel quantities, each with its title and a labelled
// colour bar (the layout of explain/legend.hpp: the image's pixels start below the title strip).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vsd/frame.hpp"

namespace vsd {

// Creates the --explain folder (and its parents) if need be; throws vsd::Error("DIR: cannot create
// explain folder: <reason>").
void make_explain_folder(const std::string& dir);

// A perceptual heat-map colour for t in [0, 1] (near-black through violet and red to pale yellow).
Rgba8 heat_color(double t);

// A picture in words: what it shows, the quantity its colours stand for (name and unit), and what
// the background colour means.
struct Caption {
  std::string title, quantity, background;
};

// A heat map of non-negative per-pixel counts, 0 near-black and `max_value` the hottest colour,
// with a bar of one band per count from 0 to max_value and a swatch of the 0 colour labelled
// caption.background.
Frame heatmap_picture(int width, int height, const std::vector<uint32_t>& counts,
                      uint32_t max_value, const Caption& caption);

// How gray_picture maps values: integer values (fixed-point codes) get integer ticks; near is
// white, at the lowest value unless high_is_white (reversed-Z, where larger is nearer).
struct GrayScale {
  bool integer = false;
  bool high_is_white = false;
};

// A grey picture of per-pixel values, normalised over the finite values present, with a bar
// from the lowest to the highest; non-finite values (background) are dark blue, explained by a
// swatch labelled caption.background.
Frame gray_picture(int width, int height, const std::vector<double>& values, const Caption& caption,
                   GrayScale scale = {});

}  // namespace vsd
