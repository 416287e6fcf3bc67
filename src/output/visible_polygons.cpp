// --visible-polygons: what each face shows, as exact polygons, from a frame's display list
// (Frame::polygons in drawing order) cut by core/visible_regions.
#include <cmath>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "core/polygon2d.hpp"
#include "core/visible_regions.hpp"
#include "output/write_file.hpp"
#include "vsd/io.hpp"

namespace vsd {

void write_visible_polygons_json(const std::string& path, const Frame& frame) {
  const PolygonList& list = frame.polygons;
  const VisibleRegions regions = visible_regions(list.points, list.offsets, list.face);
  struct Face {
    double projected = 0, visible = 0;
    nlohmann::ordered_json polygons = nlohmann::ordered_json::array();
  };
  std::map<int32_t, Face> faces;  // by face id
  for (size_t i = 0; i < list.size(); ++i) {
    Face& f = faces[list.face[i]];
    // A face's entries in a display list are the fragments it was split into: they tile it.
    f.projected += std::fabs(signed_area(list.corners(i)));
    f.visible += regions.visible_area[i];
    for (uint32_t k = regions.first_piece[i]; k < regions.first_piece[i + 1]; ++k) {
      nlohmann::ordered_json piece = nlohmann::ordered_json::array();
      for (const glm::dvec2& p : regions.pieces[k]) piece.push_back({p.x, p.y});
      f.polygons.push_back(std::move(piece));
    }
  }
  nlohmann::ordered_json out;
  out["width"] = frame.width;
  out["height"] = frame.height;
  out["faces"] = nlohmann::ordered_json::array();
  for (auto& [id, f] : faces) {
    out["faces"].push_back({{"face", id},
                            {"projected_area", f.projected},
                            {"visible_area", f.visible},
                            {"visible_share", f.projected > 0 ? f.visible / f.projected : 0.0},
                            {"polygons", std::move(f.polygons)}});
  }
  const std::string text = out.dump() + "\n";
  write_file(path, text.data(), text.size());
}

}  // namespace vsd
