#include "algorithms/scanline/scan_tables.hpp"

#include <algorithm>
#include <cstdio>

#include "core/hash.hpp"

namespace vsd {

void ScanStats::add(const ScanStats& o) {
  rows += o.rows, spans += o.spans, crossings += o.crossings;
  depth_comparisons += o.depth_comparisons, penetration_splits += o.penetration_splits;
  coherent_rows += o.coherent_rows, coherence_reuses += o.coherence_reuses;
  coherence_tries += o.coherence_tries;
  sort_swaps += o.sort_swaps, active_sum += o.active_sum;
  spans_inserted += o.spans_inserted, spans_hidden += o.spans_hidden;
  pixel_writes += o.pixel_writes;
  active_max = std::max(active_max, o.active_max), in_max = std::max(in_max, o.in_max);
}

void ScanTables::begin_band(int y0, int y1, int width, std::vector<const RasterTriangle*> triangles,
                            bool coherence, std::span<const uint32_t> rank) {
  y0_ = y0, y1_ = y1, width_ = width, coherence_ = coherence, rank_ = rank;
  // The edge table: the band's triangles bucket-sorted by their first row in the band, each
  // bucket in drawing order.
  bucket_.assign(size_t(y1 - y0) + 1, 0);
  for (const RasterTriangle* t : triangles) ++bucket_[size_t(std::max<int>(t->ymin, y0) - y0) + 1];
  for (size_t r = 1; r < bucket_.size(); ++r) bucket_[r] += bucket_[r - 1];
  triangles_.resize(triangles.size());
  std::vector<uint32_t> fill(bucket_.begin(), bucket_.end() - 1);
  for (const RasterTriangle* t : triangles) {
    triangles_[fill[size_t(std::max<int>(t->ymin, y0) - y0)]++] = t;
  }
  active_.clear();
  crossings_.clear();
  in_.clear();
}

// The edges' intercepts at row y, as raster/scan.hpp's for_each_span keeps them: for edge i,
// E(x) = D x + N with D = 256 ea and N = 128 ea + eb (256 y + 128) + ec.
void ScanTables::activate(const RasterTriangle* t, int y) {
  Active a;
  a.t = t;
  a.hash = splitmix64(uint64_t(reinterpret_cast<uintptr_t>(t)));  // kept for the whole band
  for (int i = 0; i < 3; ++i) {
    const int64_t d = t->ea[i] * kSubpixel;
    const int64_t n =
        t->ea[i] * (kSubpixel / 2) + t->eb[i] * (int64_t(y) * kSubpixel + kSubpixel / 2) + t->ec[i];
    a.kind[i] = int8_t(d > 0 ? 1 : (d < 0 ? -1 : 0));
    a.flat_n[i] = n;
    if (a.kind[i] != 0) a.edge[i] = detail::FloorStepper(n, d > 0 ? d : -d, t->eb[i] * kSubpixel);
  }
  active_.push_back(a);
}

// This row's covered pixels from the tightest bounds, then every intercept one row on.
void ScanTables::step(Active& a) {
  int64_t lo = a.t->xmin, hi = a.t->xmax;
  for (int i = 0; i < 3; ++i) {
    if (a.kind[i] > 0) {
      lo = std::max(lo, -a.edge[i].quotient);
      a.edge[i].next();
    } else if (a.kind[i] < 0) {
      hi = std::min(hi, a.edge[i].quotient);
      a.edge[i].next();
    } else {
      if (a.flat_n[i] < 0) hi = lo - 1;
      a.flat_n[i] += a.t->eb[i] * kSubpixel;
    }
  }
  a.lo = int32_t(lo), a.hi = int32_t(hi);
}

bool ScanTables::nearer(uint32_t i, uint32_t j, int x, int y) {
  ++stats_.depth_comparisons;
  const RasterTriangle &a = *active_[i].t, &b = *active_[j].t;
  const double ka = a.z_at(x, y), kb = b.z_at(x, y);
  return ka > kb || (ka == kb && a.prim < b.prim);
}

// Where two planes cross along row y: the first pixel in (a, b] where o is nearer than w, given
// w nearer at a and o nearer at b (by bisection, on the same evaluations as every comparison).
int ScanTables::first_nearer(uint32_t o, uint32_t w, int a, int b, int y) {
  while (b - a > 1) {
    const int m = a + (b - a) / 2;
    (nearer(o, w, m, y) ? b : a) = m;
  }
  return b;
}

uint32_t ScanTables::nearest(int x, int y) {
  uint32_t w = in_[0];
  for (size_t k = 1; k < in_.size(); ++k) {
    if (nearer(in_[k], w, x, y)) w = in_[k];
  }
  return w;
}

// Pixels [xa, xb) of row y, with the triangles of in_ "in" throughout. `previous` is the winner of
// the same span on the previous row when the crossings kept their order (-1: none).
void ScanTables::decide(int xa, int xb, int y, int32_t previous, int32_t* winner, uint8_t* kind,
                        int32_t& decided) {
  const auto fill = [&](int from, int to, int32_t value, uint8_t k) {
    std::fill(winner + from, winner + to, value);
    if (kind) std::fill(kind + from, kind + to, k);
  };
  if (in_.empty()) {
    fill(xa, xb, -1, 0);
    decided = -1;
    return;
  }
  ++stats_.spans;
  if (in_.size() == 1) {
    fill(xa, xb, int32_t(active_[in_[0]].t->prim), 1);
    decided = int32_t(in_[0]);
    return;
  }
  // Depths are linear along the row: a triangle nearest at both ends of the span is nearest
  // throughout, so last row's winner needs checking only there.
  if (previous >= 0) {
    const auto w = uint32_t(previous);
    bool holds = true;
    for (const uint32_t o : in_) {
      if (o != w && (nearer(o, w, xa, y) || nearer(o, w, xb - 1, y))) {
        holds = false;
        break;
      }
    }
    if (holds) {
      ++stats_.coherence_reuses;
      fill(xa, xb, int32_t(active_[w].t->prim), 3);
      decided = previous;
      return;
    }
  }
  int x = xa;
  uint32_t w = nearest(x, y);
  bool split = false;
  for (;;) {
    // The first pixel after x where another triangle comes nearer than w.
    int first = xb;
    for (const uint32_t o : in_) {
      if (o != w && nearer(o, w, xb - 1, y))
        first = std::min(first, first_nearer(o, w, x, xb - 1, y));
    }
    fill(x, first, int32_t(active_[w].t->prim), split ? 4 : 2);
    if (first == xb) break;
    ++stats_.penetration_splits;
    split = true;
    x = first;
    w = nearest(x, y);
  }
  decided = split ? -1 : int32_t(w);
}

// Triangles whose last row has passed leave the active table (the survivors renumbered, in the
// crossings too); the edge table's triangles that start on row y enter; every active triangle's
// covered pixels on row y come from its intercepts. Returns whether the active set changed.
bool ScanTables::advance(int y) {
  bool changed = false;
  std::vector<uint32_t>& renumber = in_pos_;
  renumber.assign(active_.size(), ~0u);
  size_t kept = 0;
  for (size_t i = 0; i < active_.size(); ++i) {
    if (active_[i].t->ymax < y) continue;
    renumber[i] = uint32_t(kept);
    active_[kept++] = active_[i];
  }
  if (kept != active_.size()) changed = true;
  active_.resize(kept);
  for (Crossing& c : crossings_) {
    c.active = renumber[c.active];
    if (c.winner >= 0) c.winner = int32_t(renumber[size_t(c.winner)]);
    if (c.winner == int32_t(~0u)) c.winner = -1;
  }
  const size_t listed = active_.size();
  const size_t r = size_t(y - y0_);
  for (uint32_t k = bucket_[r]; k < bucket_[r + 1]; ++k) activate(triangles_[k], y);
  if (active_.size() != listed) changed = true;
  for (Active& a : active_) step(a), a.alive = false;  // alive: has crossings on this row
  return changed;
}

void ScanTables::row(int y, int32_t* winner, uint8_t* span_kind) {
  if (!rank_.empty()) return row_sorted(y, winner, span_kind);
  bool changed = advance(y);

  // The crossings keep the previous row's order where they can (edge coherence): refreshed in
  // place, the gone ones dropped, the new ones appended.
  next_.clear();
  for (const Crossing& c : crossings_) {
    if (c.active == ~0u) continue;
    Active& a = active_[c.active];
    if (a.lo > a.hi) {
      changed = true;
      continue;
    }
    a.alive = true;
    Crossing moved = c;
    moved.x = c.in ? a.lo : a.hi + 1;
    next_.push_back(moved);
  }
  const size_t kept = next_.size();
  for (uint32_t i = 0; i < active_.size(); ++i) {
    Active& a = active_[i];
    if (a.alive || a.lo > a.hi) continue;
    a.alive = true;
    changed = true;
    next_.push_back({a.lo, i, true});
    next_.push_back({a.hi + 1, i, false});
  }
  // Re-sorted by insertion, which costs one pass when nothing swapped; the new crossings are
  // sorted apart and merged in.
  uint64_t swaps = 0;
  const auto by_x = [](const Crossing& a, const Crossing& b) { return a.x < b.x; };
  if (coherence_) {
    for (size_t i = 1; i < kept; ++i) {
      const Crossing c = next_[i];
      size_t j = i;
      for (; j > 0 && next_[j - 1].x > c.x; --j) next_[j] = next_[j - 1];
      next_[j] = c;
      swaps += i - j;
    }
    std::sort(next_.begin() + std::ptrdiff_t(kept), next_.end(), by_x);
    std::inplace_merge(next_.begin(), next_.begin() + std::ptrdiff_t(kept), next_.end(), by_x);
  } else {
    std::sort(next_.begin(), next_.end(), by_x);
  }
  stats_.sort_swaps += swaps;
  const bool coherent = coherence_ && !changed && swaps == 0;
  stats_.coherent_rows += coherent;
  crossings_.swap(next_);

  // Walk the crossings left to right, toggling in/out flags; each gap between crossings is a span.
  in_.clear();
  in_pos_.assign(active_.size(), 0);
  for (Active& a : active_) a.in = false;
  uint64_t in_hash = 0;
  int x = 0;
  for (size_t j = 0; j < crossings_.size(); ++j) {
    Crossing& c = crossings_[j];
    if (c.x > x) {  // the span before c: pixels [x, c.x)
      int32_t previous = -1;
      if (coherence_ && j > 0) {
        const Crossing& open = crossings_[j - 1];
        if (open.next == active_[c.active].t && open.next_in == c.in && open.in_hash == in_hash &&
            open.winner >= 0 && active_[size_t(open.winner)].in) {
          previous = open.winner;
          ++stats_.coherence_tries;
        }
      }
      int32_t decided = -1;
      decide(x, c.x, y, previous, winner, span_kind, decided);
      if (j > 0) crossings_[j - 1].winner = decided;
      x = c.x;
    } else if (j > 0) {
      crossings_[j - 1].winner = -1;
    }
    Active& a = active_[c.active];
    a.in = c.in;
    in_hash ^= a.hash;
    if (c.in) {
      in_pos_[c.active] = uint32_t(in_.size());
      in_.push_back(c.active);
      stats_.in_max = std::max<uint64_t>(stats_.in_max, in_.size());
    } else {
      const uint32_t at = in_pos_[c.active];
      in_[at] = in_.back();
      in_pos_[in_[at]] = at;
      in_.pop_back();
    }
    // What the next row needs to know of the span that follows c.
    c.in_hash = in_hash;
    c.next = j + 1 < crossings_.size() ? active_[crossings_[j + 1].active].t : nullptr;
    c.next_in = j + 1 < crossings_.size() && crossings_[j + 1].in;
  }
  int32_t unused = -1;
  if (x < width_) decide(x, width_, y, -1, winner, span_kind, unused);
  ++stats_.rows;
  stats_.crossings += crossings_.size();
  stats_.active_sum += active_.size();
  stats_.active_max = std::max<uint64_t>(stats_.active_max, active_.size());
}

// The sorted-span variant: the row's triangle spans inserted nearest first (by each triangle's
// nearest depth) into a list of disjoint pieces; where a span overlaps a piece the two are compared
// at the overlap's ends, and split where their planes cross, so what is drawn first mostly hides
// the rest and each pixel is written once, when the row is done.
void ScanTables::row_sorted(int y, int32_t* winner, uint8_t* span_kind) {
  advance(y);
  order_.clear();
  for (uint32_t i = 0; i < active_.size(); ++i) {
    if (active_[i].lo <= active_[i].hi) order_.push_back(i);
  }
  std::sort(order_.begin(), order_.end(), [&](uint32_t a, uint32_t b) {
    return rank_[active_[a].t->prim] < rank_[active_[b].t->prim];
  });
  pieces_.clear();
  for (const uint32_t i : order_) insert_span(i, y);
  int x = 0;
  for (const Piece& p : pieces_) {
    std::fill(winner + x, winner + p.x0, -1);
    std::fill(winner + p.x0, winner + p.x1, int32_t(active_[p.active].t->prim));
    if (span_kind) {
      std::fill(span_kind + x, span_kind + p.x0, uint8_t(0));
      std::fill(span_kind + p.x0, span_kind + p.x1, p.kind);
    }
    stats_.pixel_writes += uint64_t(p.x1 - p.x0);
    x = p.x1;
  }
  std::fill(winner + x, winner + width_, -1);
  if (span_kind) std::fill(span_kind + x, span_kind + width_, uint8_t(0));
  ++stats_.rows;
  stats_.spans += pieces_.size();
  stats_.crossings += 2 * order_.size();
  stats_.active_sum += active_.size();
  stats_.active_max = std::max<uint64_t>(stats_.active_max, active_.size());
}

void ScanTables::insert_span(uint32_t i, int y) {
  ++stats_.spans_inserted;
  const int lo = active_[i].lo, end = active_[i].hi + 1;
  // The pieces the span overlaps: [first, last).
  const auto first = std::partition_point(pieces_.begin(), pieces_.end(),
                                          [&](const Piece& p) { return p.x1 <= lo; });
  auto last = first;
  while (last != pieces_.end() && last->x0 < end) ++last;
  replacement_.clear();
  const auto put = [&](int a, int b, uint32_t who, uint8_t kind) {
    if (a >= b) return;
    if (!replacement_.empty() && replacement_.back().active == who && replacement_.back().x1 == a) {
      replacement_.back().x1 = b;
      return;
    }
    replacement_.push_back({a, b, who, kind});
  };
  bool shows = false;
  int x = lo;
  for (auto q = first; q != last; ++q) {
    if (q->x0 < lo) put(q->x0, lo, q->active, q->kind);  // q's part left of the span
    if (x < q->x0) put(x, q->x0, i, 1), shows = true;    // a gap: the span shows
    const int a = std::max(q->x0, lo), b = std::min(q->x1, end);
    // The overlap [a, b): the nearer of the two at each pixel, by bisection where they cross.
    int at = a;
    uint32_t w = nearer(i, q->active, a, y) ? i : q->active;
    while (at < b) {
      const uint32_t o = w == i ? q->active : i;
      int next = b;
      if (nearer(o, w, b - 1, y)) {
        next = first_nearer(o, w, at, b - 1, y);
        ++stats_.penetration_splits;
      }
      put(at, next, w, w == i ? uint8_t(2) : q->kind);
      shows = shows || w == i;
      at = next;
      w = o;
    }
    if (q->x1 > end) put(end, q->x1, q->active, q->kind);  // q's part right of the span
    x = std::max(x, b);
  }
  if (x < end) put(x, end, i, 1), shows = true;
  if (!shows) ++stats_.spans_hidden;
  const auto at = pieces_.erase(first, last);
  pieces_.insert(at, replacement_.begin(), replacement_.end());
}

std::string ScanTables::describe(std::span<const int32_t> face_of_prim) const {
  std::string out = "active triangles (" + std::to_string(active_.size()) + "):\n";
  char line[160];
  for (size_t i = 0; i < active_.size(); ++i) {
    const Active& a = active_[i];
    std::snprintf(line, sizeof line, "  #%zu face %d: rows %d..%d, covers x %d..%d%s\n", i,
                  face_of_prim[a.t->prim], a.t->ymin, a.t->ymax, a.lo, a.hi,
                  a.lo > a.hi ? " (nothing on this row)" : "");
    out += line;
  }
  out += "crossings in x order (in/out flag toggled; then the triangles in):\n";
  size_t in = 0;
  for (const Crossing& c : crossings_) {
    in += c.in ? 1 : 0;
    in -= c.in ? 0 : 1;
    std::snprintf(line, sizeof line, "  x %6d  #%u face %d %s  -> %zu in\n", c.x, c.active,
                  face_of_prim[active_[c.active].t->prim], c.in ? "IN " : "OUT", in);
    out += line;
  }
  return out;
}

}  // namespace vsd
