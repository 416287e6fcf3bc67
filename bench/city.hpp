// A generated city for the benchmarks (never committed: it is made in memory each run): a grid of
// blocks with streets between them, each block holding lots with a building of random height, each
// facade a grid of recessed windows (the triangles of a detailed city model: many small ones, large
// depth complexity along a street), a roof on each building and a ground under it all. One mesh of
// triangles only, so every peer sees exactly the same triangles. World units are metres, y up.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include <glm/glm.hpp>

#include "vsd/camera.hpp"
#include "vsd/scene.hpp"

namespace vsd::bench {

struct CityLayout {
  int blocks = 8;        // blocks per side
  int lots = 3;          // lots per block side
  double lot = 24.0;     // metres per lot side
  double setback = 2.0;  // from the lot's edge to the building
  double street = 20.0;  // between blocks
  double bay = 4.0;      // window columns
  double storey = 3.5;   // window rows
  double recess = 0.3;   // how deep the windows sit
  double pitch() const { return lots * lot + street; }

  // Denser: narrower lots and streets, one window column a facade and taller window rows (so
  // taller buildings), so a street-level ray crosses many more facades. Depth complexity from
  // city_street_view (z-buffer fragments per pixel of the whole picture): the default layout's 8
  // blocks 7.5; dense(20), 7.13 million triangles, 23.7 (the issue's "depth complexity 20 from
  // street level").
  static CityLayout dense(int blocks) {
    CityLayout c;
    c.blocks = blocks, c.lots = 4, c.lot = 16.0, c.street = 8.0, c.bay = 16.0, c.storey = 8.0;
    return c;
  }
};

namespace city_detail {

// Two triangles of the quad p0 p1 p2 p3, counter-clockwise as seen from outside.
inline void quad(Mesh& m, const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2,
                 const glm::dvec3& p3, uint32_t material) {
  const auto first = uint32_t(m.positions.size());
  for (const glm::dvec3& p : {p0, p1, p2, p3}) m.positions.emplace_back(glm::vec3(p));
  m.add_face({first, first + 1, first + 2}, material);
  m.add_face({first, first + 2, first + 3}, material);
}

// A wall seen from outside: `origin` its bottom left corner, `right` along it (unit), height and
// width in metres; the outward normal is right x up. Every cell of bays x storeys is a window
// recessed by `recess` inside a frame; the frame is eight quads so no corner lies on another
// quad's edge (no T-junctions, so no cracks for rounding to open).
inline void facade(Mesh& m, const glm::dvec3& origin, const glm::dvec3& right, double width,
                   double height, const CityLayout& c) {
  const glm::dvec3 up(0, 1, 0), in = -glm::cross(right, up) * c.recess;
  const int cols = std::max(1, int(width / c.bay)), rows = std::max(1, int(height / c.storey));
  const double cw = width / cols, ch = height / rows, mw = cw * 0.2, mh = ch * 0.25;
  auto at = [&](double s, double t) { return origin + right * s + up * t; };
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      const double s[4] = {i * cw, i * cw + mw, (i + 1) * cw - mw, (i + 1) * cw};
      const double t[4] = {j * ch, j * ch + mh, (j + 1) * ch - mh, (j + 1) * ch};
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
          if (a == 1 && b == 1) continue;  // the window
          quad(m, at(s[a], t[b]), at(s[a + 1], t[b]), at(s[a + 1], t[b + 1]), at(s[a], t[b + 1]),
               0);
        }
      }
      const glm::dvec3 w00 = at(s[1], t[1]), w10 = at(s[2], t[1]), w11 = at(s[2], t[2]),
                       w01 = at(s[1], t[2]);
      quad(m, w00 + in, w10 + in, w11 + in, w01 + in, 1);  // the glass
      quad(m, w00, w00 + in, w01 + in, w01, 0);            // the reveals, facing into the hole
      quad(m, w10 + in, w10, w11, w11 + in, 0);
      quad(m, w00, w10, w10 + in, w00 + in, 0);
      quad(m, w01 + in, w11 + in, w11, w01, 0);
    }
  }
}

}  // namespace city_detail

// The city, its triangles in one mesh; materials 0 walls, 1 glass, 2 roofs and ground.
inline Scene city(const CityLayout& c, uint32_t seed = 1) {
  using city_detail::quad;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Mesh m;
  m.name = "city";
  for (int bz = 0; bz < c.blocks; ++bz) {
    for (int bx = 0; bx < c.blocks; ++bx) {
      // Taller towards the middle, as cities are.
      const double middle =
          1.0 -
          glm::length(glm::dvec2(bx + 0.5, bz + 0.5) / double(c.blocks) - glm::dvec2(0.5)) * 1.4;
      for (int lz = 0; lz < c.lots; ++lz) {
        for (int lx = 0; lx < c.lots; ++lx) {
          const double x0 = bx * c.pitch() + c.street * 0.5 + lx * c.lot + c.setback;
          const double z0 = bz * c.pitch() + c.street * 0.5 + lz * c.lot + c.setback;
          const double x1 = x0 + c.lot - 2 * c.setback, z1 = z0 + c.lot - 2 * c.setback;
          const double h =
              c.storey * std::round((3 + u(rng) * 6 + std::max(0.0, middle) * 20 * u(rng)));
          city_detail::facade(m, {x0, 0, z1}, {1, 0, 0}, x1 - x0, h, c);   // +z
          city_detail::facade(m, {x1, 0, z1}, {0, 0, -1}, z1 - z0, h, c);  // +x
          city_detail::facade(m, {x1, 0, z0}, {-1, 0, 0}, x1 - x0, h, c);  // -z
          city_detail::facade(m, {x0, 0, z0}, {0, 0, 1}, z1 - z0, h, c);   // -x
          quad(m, {x0, h, z1}, {x1, h, z1}, {x1, h, z0}, {x0, h, z0}, 2);
        }
      }
      const double g0 = bx * c.pitch(), g1 = g0 + c.pitch();
      const double h0 = bz * c.pitch(), h1 = h0 + c.pitch();
      quad(m, {g0, 0, h1}, {g1, 0, h1}, {g1, 0, h0}, {g0, 0, h0}, 2);
    }
  }
  Scene s;
  s.materials = {Material{"wall", {0.75f, 0.68f, 0.58f}}, Material{"glass", {0.25f, 0.35f, 0.45f}},
                 Material{"roof", {0.45f, 0.45f, 0.47f}}};
  s.meshes.push_back(std::move(m));
  s.objects.push_back(Object{});
  return s;
}

// Street level: eye height at a crossing one block in from the city's corner, looking along the
// street across the city and turned a little towards the blocks on one side, so the picture holds
// near facades, far ones down the street and the sky.
inline View city_street_view(const CityLayout& c, int width, int height) {
  View v;
  v.width = width, v.height = height;
  const double x = c.pitch(), z = c.pitch();
  v.camera.eye = {x, 1.7, z};
  v.camera.target = v.camera.eye + glm::dvec3(std::sin(0.35), 0.08, std::cos(0.35)) * 100.0;
  v.camera.up = {0, 1, 0};
  v.camera.fovy = 60;
  v.camera.near = 0.1;
  v.camera.far = 4.0 * c.blocks * c.pitch();
  return v;
}

}  // namespace vsd::bench
