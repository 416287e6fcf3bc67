// SVG of a frame's vector output (Frame::polygons): the polygons in drawing order, so any SVG
// viewer paints them as the algorithm did, coloured as the PNG's flat shading.
//
// Seams: a renderer anti-aliases each path on its own, so two paths sharing an edge leave a faint
// line of background between them (conflation). Runs of consecutive polygons of one face (the
// fragments an algorithm split it into) become one path, which has no inner edges; between paths,
// each is stroked in its own colour a quarter pixel either side, which covers the seam.
#include <cstdio>
#include <string>

#include "output/write_file.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"
#include "vsd/shade.hpp"

namespace vsd {

namespace {

std::string hex(Rgba8 c) {
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", c.r, c.g, c.b);
  return s;
}

void append_number(std::string& out, double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.3f", v);
  std::string t(s);
  while (t.back() == '0') t.pop_back();  // 12.500 -> 12.5, 3.000 -> 3
  if (t.back() == '.') t.pop_back();
  if (t == "-0") t = "0";
  out += t;
}

}  // namespace

void write_svg(const std::string& path, const Frame& frame, const FlatColors& colors) {
  const PolygonList& list = frame.polygons;
  std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  const std::string w = std::to_string(frame.width), h = std::to_string(frame.height);
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + w + "\" height=\"" + h +
         "\" viewBox=\"0 0 " + w + " " + h + "\">\n";
  svg +=
      "<rect width=\"" + w + "\" height=\"" + h + "\" fill=\"" + hex(colors.background) + "\"/>\n";
  for (size_t i = 0; i < list.size();) {
    const int32_t face = list.face[i];
    if (face < 0 || size_t(face) >= colors.face.size()) {
      throw Error(path + ": cannot write: polygon " + std::to_string(i) + " has face id " +
                  std::to_string(face) + ", not in the scene (" +
                  std::to_string(colors.face.size()) + " faces)");
    }
    const std::string color = hex(colors.face[size_t(face)]);
    svg += "<path data-face=\"" + std::to_string(face) + "\" fill=\"" + color + "\" stroke=\"" +
           color + "\" stroke-width=\"0.5\" stroke-linejoin=\"round\" d=\"";
    for (const size_t first = i; i < list.size() && list.face[i] == face; ++i) {
      const auto corners = list.corners(i);
      for (size_t k = 0; k < corners.size(); ++k) {
        svg += k > 0 ? " L" : (i > first ? " M" : "M");
        append_number(svg, corners[k].x);
        svg += ' ';
        append_number(svg, corners[k].y);
      }
      svg += " Z";
    }
    svg += "\"/>\n";
  }
  svg += "</svg>\n";
  write_file(path, svg.data(), svg.size());
}

}  // namespace vsd
