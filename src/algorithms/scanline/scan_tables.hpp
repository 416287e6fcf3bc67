// The tables of the scan-line algorithm, for one band of rows (the notes' edge table, active edge
// table and polygon table with its in/out flags), and the visible-span decision on each row.
//
// The primitives are the shared rasteriser's set-up triangles (raster/triangle_setup: clipped,
// snapped, with exact integer edge functions and the top-left rule folded in), so a row's spans
// cover exactly the pixels the z-buffer's would. Each triangle's edges step their x-intercepts
// from row to row as exact quotients and remainders (a DDA in integers, no division per row); on
// a row, a triangle's crossings are the tightest of its lower-bound edges (its "in" at x) and of
// its upper-bound edges (its "out" after x): for a convex triangle that is the edge whose y-range
// holds the row, and it is exactly the pixels whose centres the fill rule covers.
//
// The crossings of the row, sorted by x, cut it into spans; walking them toggles each triangle's
// in/out flag. Per span the visible triangle among those "in" comes from their depth planes; where
// two planes cross inside a span (penetrating polygons), the span is split at the first pixel
// where the order changes — non-penetration is never assumed.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "raster/scan.hpp"
#include "raster/triangle_setup.hpp"

namespace vsd {

struct ScanStats {
  uint64_t rows = 0;                // rows processed
  uint64_t spans = 0;               // spans of non-zero width decided (background included)
  uint64_t crossings = 0;           // edge crossings on the rows (two per triangle and row)
  uint64_t depth_comparisons = 0;   // comparisons of two triangles' depths at a pixel
  uint64_t penetration_splits = 0;  // spans split where two planes cross
  uint64_t coherent_rows = 0;       // rows whose crossings kept the previous row's order
  uint64_t coherence_tries = 0;     // spans bounded as on the previous row, over the same set
  uint64_t coherence_reuses = 0;    // of those, spans the previous row's winner still wins
  uint64_t sort_swaps = 0;          // swaps re-sorting the crossings (edge coherence)
  uint64_t active_sum = 0, active_max = 0;  // active triangles per row
  uint64_t in_max = 0;                      // most triangles "in" at once
  // The sorted-span variant: triangle spans inserted, those wholly hidden on insertion, and the
  // pixels written when each row is done (each once).
  uint64_t spans_inserted = 0, spans_hidden = 0, pixel_writes = 0;

  void add(const ScanStats& o);
};

// One crossing of the row: where triangle `active` goes in (x = its first covered pixel) or out
// (x = one past its last). It remembers the span that followed it on the previous row — the
// crossing that closed it, a hash of the triangles "in" there and the winner — so a span bounded
// by the same two edges over the same triangles can try that winner first.
struct Crossing {
  int32_t x;
  uint32_t active;  // index into ScanTables' active triangles
  bool in;
  bool next_in = false;
  const RasterTriangle* next = nullptr;
  uint64_t in_hash = 0;
  int32_t winner = -1;  // an active index, -1: none or split
};

class ScanTables {
 public:
  // Starts a band of rows [y0, y1) of a picture `width` wide: `triangles` are those overlapping
  // it, in drawing order (a triangle's `prim` orders ties in depth: the first drawn wins, as in the
  // z-buffer); their depth keys are reversed (larger is nearer). The edge table buckets them by
  // their first row in the band.
  // With `rank` (per prim: its place front to back), the rows are decided by the sorted-span
  // variant instead (row()).
  void begin_band(int y0, int y1, int width, std::vector<const RasterTriangle*> triangles,
                  bool coherence, std::span<const uint32_t> rank = {});

  // Decides row y (rows in order from y0): winner[x] gets the visible triangle's prim, or -1.
  // With `span_kind` (explain pictures) it also gets per pixel 0: background, 1: one triangle in,
  // 2: decided by depth, 3: decided by the previous row's winner, 4: after a penetration split.
  void row(int y, int32_t* winner, uint8_t* span_kind = nullptr);

  const ScanStats& stats() const { return stats_; }
  void clear_stats() { stats_ = {}; }
  // The active triangles and the crossings of the last row, for the explain text.
  std::string describe(std::span<const int32_t> face_of_prim) const;

 private:
  struct Active {
    const RasterTriangle* t;
    detail::FloorStepper edge[3];
    int64_t flat_n[3];
    int8_t kind[3];           // +1 a lower bound on x, -1 an upper bound, 0 horizontal
    int32_t lo = 0, hi = -1;  // this row's covered pixels
    uint64_t hash = 0;        // of the triangle, for the hash of a span's set
    bool alive = true;
    bool in = false;
  };
  struct Piece {  // the sorted-span variant's row: disjoint pieces [x0, x1) of one triangle
    int x0, x1;
    uint32_t active;
    uint8_t kind;
  };
  bool advance(int y);
  void row_sorted(int y, int32_t* winner, uint8_t* span_kind);
  void insert_span(uint32_t i, int y);
  void activate(const RasterTriangle* t, int y);
  void step(Active& a);
  bool nearer(uint32_t i, uint32_t j, int x, int y);
  uint32_t nearest(int x, int y);
  int first_nearer(uint32_t o, uint32_t w, int a, int b, int y);
  void decide(int xa, int xb, int y, int32_t previous, int32_t* winner, uint8_t* kind,
              int32_t& decided);

  int y0_ = 0, y1_ = 0, width_ = 0;
  bool coherence_ = true;
  std::span<const uint32_t> rank_;
  std::vector<uint32_t> order_;
  std::vector<Piece> pieces_, replacement_;
  std::vector<const RasterTriangle*> triangles_;
  std::vector<uint32_t> bucket_;  // bucket_[r - y0 .. r - y0 + 1): triangles starting on row r
  std::vector<Active> active_;
  std::vector<Crossing> crossings_, next_;
  std::vector<uint32_t> in_;      // active indices "in" now
  std::vector<uint32_t> in_pos_;  // per active: its place in in_
  ScanStats stats_;
};

}  // namespace vsd
