// The A-buffer proper (Carpenter 1984; notes 000 slides 9-13): per pixel of a tile, either a plain
// entry — one fragment, typically an opaque face covering the whole pixel, held in the pixel's own
// record — or a list of fragments sorted front to back, the first held in the pixel and the rest in
// the tile's pool.
//
// Insertion (the first pass): an opaque fragment covering the whole pixel replaces everything
// behind it; a partial or transparent one is inserted by depth and keeps what is behind it; a
// fragment behind opaque fragments that together cover its samples is dropped, and so are the
// fragments a new opaque one hides that way. Fragments of one face (a polygon triangulated, its
// triangles meeting inside the pixel) are merged into one: they share a plane and a colour.
//
// Resolve (the second pass): front to back, each fragment's samples that nearer opaque fragments
// have not covered take its colour in proportion to its opacity, the rest of the light passing on.
// Where two fragments' depth ranges overlap (faces interpenetrating inside the pixel) the nearer
// one at each sample is found from their planes, and the farther one's samples there move behind
// it: a fragment is split where the depths cross, as Carpenter splits it.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "algorithms/abuffer/coverage.hpp"

namespace vsd::abuffer {

// A face clipped to a pixel. Depth is the rasteriser's reversed depth key (1 - window z: larger is
// nearer), a plane over the pixel given by its value at the centre and its steps per pixel.
struct Fragment {
  float z = 0, dzdx = 0, dzdy = 0;
  float front = 0, back = 0;  // the plane's nearest and farthest key over the pixel square
  Mask mask = 0;
  int32_t face = -1;
  int32_t next = -1;  // the pool index of the next fragment back, -1 for none

  static Fragment make(double z, double dzdx, double dzdy, Mask mask, int32_t face) {
    const double reach = 0.5 * (std::abs(dzdx) + std::abs(dzdy));
    return {float(z), float(dzdx), float(dzdy), float(z + reach), float(z - reach), mask, face, -1};
  }
};

struct InsertCounts {
  uint64_t inserted = 0;  // fragments handed to insert()
  uint64_t hidden = 0;    // dropped or removed: behind opaque coverage of all their samples
  uint64_t merges = 0;    // merged into a fragment of the same face
};

struct ResolveCounts {
  uint64_t pixels = 0;       // pixels with any fragment
  uint64_t fragments = 0;    // fragments in their lists at the resolve
  uint64_t list_pixels = 0;  // pixels that needed a list (anything but one opaque full fragment)
  uint64_t splits = 0;       // fragments split where another's depth crosses theirs
  uint32_t max_fragments = 0;
};

// A term of a pixel's colour: the samples `mask` see face `face` (-1: the background) with the
// weight `weight` (its opacity times the light that reaches it).
struct Term {
  int32_t face;
  float weight;
  Mask mask;
};

class FragmentBuffer {
 public:
  // Empties `pixels` pixels. `opacity` is per face id (1: opaque) and must outlive the use.
  void reset(size_t pixels, std::span<const float> opacity);

  void insert(size_t pixel, const Fragment& f, InsertCounts& counts);

  // The fragments of a pixel, front to back.
  size_t fragments(size_t pixel) const;
  void fragments(size_t pixel, std::vector<Fragment>& out) const;

  // The face of the pixel's plain entry (one opaque fragment over all of it: the resolve's only
  // term), counted as resolved; -1 for an empty pixel; kList for a pixel resolve() must do.
  static constexpr int32_t kList = -2;
  int32_t resolve_plain(size_t pixel, ResolveCounts& counts) const {
    const Fragment& h = pixels_[pixel];
    if (h.mask == 0) return -1;
    if (h.next >= 0 || h.mask != kFullMask || !opaque(h.face)) return kList;
    ++counts.pixels, ++counts.fragments;
    counts.max_fragments = std::max(counts.max_fragments, 1u);
    return h.face;
  }

  // The pixel's colour as terms, front to back, the background's last: emit(const Term&).
  template <class Emit>
  void resolve(size_t pixel, ResolveCounts& counts, Emit&& emit) {
    const int32_t plain = resolve_plain(pixel, counts);
    if (plain != kList) {
      emit(Term{plain, 1.0f, kFullMask});
      return;
    }
    gather(pixel, list_);
    ++counts.pixels, ++counts.list_pixels;
    counts.fragments += list_.size();
    counts.max_fragments = std::max(counts.max_fragments, uint32_t(list_.size()));
    counts.splits += split_crossings(list_);
    composite(list_, emit);
  }

 private:
  // Samples not yet fully covered, grouped by the share of light that still reaches them.
  struct Part {
    Mask mask;
    float light;
  };
  bool opaque(int32_t face) const { return opacity_[size_t(face)] >= 1.0f; }
  void gather(size_t pixel, std::vector<Fragment>& out) const;
  // A list's nodes: -1 is the pixel's own record, others the pool's.
  Fragment& node(size_t pixel, int32_t id) { return id < 0 ? pixels_[pixel] : pool_[size_t(id)]; }
  int32_t allocate(const Fragment& f);
  // Removes what lies behind opaque fragments covering all its samples, after node `from`;
  // `cover` and `cover_back` are those of the opaque fragments before it (`from` included).
  void prune_after(size_t pixel, int32_t from, Mask cover, float cover_back, InsertCounts& counts);
  // Merges f into node `id` when it is of the same face with other samples (a polygon's
  // triangles meeting inside the pixel: one plane, one colour).
  bool merge(size_t pixel, int32_t id, const Fragment& f, InsertCounts& counts);
  // Reorders samples where a later fragment is nearer than an earlier one; returns the splits.
  uint64_t split_crossings(std::vector<Fragment>& list) const;

  template <class Emit>
  void composite(const std::vector<Fragment>& list, Emit&& emit) {
    parts_.reserve(2 * kMaskSamples);
    parts_.assign(1, Part{kFullMask, 1.0f});
    for (const Fragment& f : list) {
      const float alpha = opacity_[size_t(f.face)];
      const size_t n = parts_.size();
      for (size_t k = 0; k < n; ++k) {
        Part& p = parts_[k];
        const Mask in = p.mask & f.mask;
        if (!in) continue;
        emit(Term{f.face, alpha * p.light, in});
        p.mask &= ~in;
        if (alpha < 1.0f) parts_.push_back({in, p.light * (1.0f - alpha)});
      }
      std::erase_if(parts_, [](const Part& p) { return p.mask == 0 || p.light <= 0.0f; });
      if (parts_.empty()) return;
    }
    for (const Part& p : parts_) emit(Term{-1, p.light, p.mask});
  }

  // What insertion knows of a pixel's list without walking it: the samples its opaque fragments
  // cover, the farthest of their depths, and its last node.
  struct Summary {
    Mask cover = 0;
    float cover_back = 0;
    int32_t tail = -1;
  };
  std::vector<Fragment> pixels_;  // the first fragment of each pixel; mask 0: empty
  std::vector<Summary> summary_;
  std::vector<Fragment> pool_;  // the rest of the lists
  std::vector<int32_t> free_;   // pool slots to reuse
  std::span<const float> opacity_;
  std::vector<Fragment> list_;  // scratch
  std::vector<int32_t> slots_;  // scratch
  std::vector<Part> parts_;     // scratch
};

}  // namespace vsd::abuffer
