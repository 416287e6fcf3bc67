#include "algorithms/abuffer/fragment_buffer.hpp"

#include <algorithm>
#include <limits>

namespace vsd::abuffer {

void FragmentBuffer::reset(size_t pixels, std::span<const float> opacity) {
  pixels_.assign(pixels, Fragment{});
  summary_.assign(pixels, Summary{});
  pool_.clear();
  free_.clear();
  opacity_ = opacity;
}

void FragmentBuffer::gather(size_t pixel, std::vector<Fragment>& out) const {
  out.clear();
  const Fragment& h = pixels_[pixel];
  if (h.mask == 0) return;
  out.push_back(h);
  for (int32_t i = h.next; i >= 0; i = pool_[size_t(i)].next) out.push_back(pool_[size_t(i)]);
}

int32_t FragmentBuffer::allocate(const Fragment& f) {
  int32_t slot;
  if (!free_.empty()) {
    slot = free_.back(), free_.pop_back();
  } else {
    slot = int32_t(pool_.size());
    pool_.emplace_back();
  }
  pool_[size_t(slot)] = f;
  return slot;
}

bool FragmentBuffer::merge(size_t pixel, int32_t id, const Fragment& f, InsertCounts& counts) {
  Fragment& g = node(pixel, id);
  if (g.face != f.face || (g.mask & f.mask)) return false;
  g.mask |= f.mask;
  g.front = std::max(g.front, f.front), g.back = std::min(g.back, f.back);
  ++counts.merges;
  if (opaque(g.face)) {
    Summary& s = summary_[pixel];
    s.cover |= f.mask, s.cover_back = std::min(s.cover_back, f.back);
  }
  return true;
}

void FragmentBuffer::prune_after(size_t pixel, int32_t from, Mask cover, float cover_back,
                                 InsertCounts& counts) {
  Summary& s = summary_[pixel];
  int32_t prev = from;
  for (int32_t id = node(pixel, from).next; id >= 0;) {
    const Fragment& g = pool_[size_t(id)];
    const int32_t next = g.next;
    if (g.front < cover_back && !(g.mask & ~cover)) {
      node(pixel, prev).next = next;
      if (s.tail == id) s.tail = prev;
      free_.push_back(id);
      ++counts.hidden;
    } else {
      if (opaque(g.face)) cover |= g.mask, cover_back = std::min(cover_back, g.back);
      prev = id;
    }
    id = next;
  }
}

void FragmentBuffer::insert(size_t pixel, const Fragment& f, InsertCounts& counts) {
  ++counts.inserted;
  Fragment& h = pixels_[pixel];
  Summary& s = summary_[pixel];
  const bool f_opaque = opaque(f.face);
  const Mask f_cover = f_opaque ? f.mask : 0;
  const float f_back = f_opaque ? f.back : std::numeric_limits<float>::infinity();
  if (h.mask == 0) {  // empty: a plain entry
    h = f;
    h.next = -1;
    s = {f_cover, f_back, -1};
    return;
  }
  // Behind the opaque fragments of the list, all of which lie in front of it, and covered.
  if (s.cover && f.front < s.cover_back && !(f.mask & ~s.cover)) {
    ++counts.hidden;
    return;
  }
  // Opaque over the whole pixel and in front of the list: it replaces what it hides.
  if (f_opaque && f.mask == kFullMask && f.back > h.front) {
    int32_t kept = -1;  // a fragment nearer somewhere than f stays (only rounding puts one here)
    for (int32_t id = h.next; id >= 0;) {
      const int32_t next = pool_[size_t(id)].next;
      if (pool_[size_t(id)].front < f.back) {
        free_.push_back(id), ++counts.hidden;
      } else {
        pool_[size_t(id)].next = kept, kept = id;
      }
      id = next;
    }
    ++counts.hidden;
    h = f;
    h.next = -1;
    s = {kFullMask, f.back, -1};
    for (int32_t id = kept; id >= 0;) {  // put back after f, farther ones last
      const int32_t next = pool_[size_t(id)].next;
      pool_[size_t(id)].next = h.next, h.next = id;
      if (s.tail < 0) s.tail = id;
      id = next;
    }
    return;
  }
  // At the back, the common place when drawing back to front: no walk.
  const Fragment& tail = node(pixel, s.tail);
  if (f.front <= tail.front) {
    if (merge(pixel, s.tail, f, counts)) return;
    const int32_t slot = allocate(f);
    pool_[size_t(slot)].next = -1;
    node(pixel, s.tail).next = slot;
    s.tail = slot;
    if (f_opaque) s.cover |= f.mask, s.cover_back = std::min(s.cover_back, f.back);
    return;
  }
  // At the front: the pixel's record moves to the pool.
  if (f.front > h.front) {
    if (merge(pixel, -1, f, counts)) {
      if (f_opaque) prune_after(pixel, -1, h.mask, h.back, counts);
      return;
    }
    const int32_t slot = allocate(h);
    if (s.tail < 0) s.tail = slot;
    h = f;
    h.next = slot;
    if (f_opaque) {
      s.cover |= f.mask, s.cover_back = std::min(s.cover_back, f.back);
      prune_after(pixel, -1, f.mask, f.back, counts);
    }
    return;
  }
  // Inside: walk to the first fragment farther than f, with the opaque cover in front of it.
  Mask cover = 0;
  float cover_back = std::numeric_limits<float>::infinity();
  int32_t prev = -1;
  for (;;) {
    const Fragment& p = node(pixel, prev);
    if (opaque(p.face)) cover |= p.mask, cover_back = std::min(cover_back, p.back);
    if (p.next < 0 || pool_[size_t(p.next)].front < f.front) break;
    prev = p.next;
  }
  if (cover && f.front < cover_back && !(f.mask & ~cover)) {
    ++counts.hidden;
    return;
  }
  const int32_t after = node(pixel, prev).next;
  const int32_t merged = merge(pixel, prev, f, counts)                  ? prev
                         : after >= 0 && merge(pixel, after, f, counts) ? after
                                                                        : kList;
  if (merged != kList) {
    const Fragment& g = node(pixel, merged);
    if (f_opaque) prune_after(pixel, merged, cover | g.mask, std::min(cover_back, g.back), counts);
    return;
  }
  const int32_t slot = allocate(f);
  pool_[size_t(slot)].next = after;
  node(pixel, prev).next = slot;
  if (after < 0) s.tail = slot;
  if (f_opaque) {
    s.cover |= f.mask, s.cover_back = std::min(s.cover_back, f.back);
    prune_after(pixel, slot, cover | f.mask, std::min(cover_back, f.back), counts);
  }
}

size_t FragmentBuffer::fragments(size_t pixel) const {
  const Fragment& h = pixels_[pixel];
  if (h.mask == 0) return 0;
  size_t n = 1;
  for (int32_t i = h.next; i >= 0; i = pool_[size_t(i)].next) ++n;
  return n;
}

void FragmentBuffer::fragments(size_t pixel, std::vector<Fragment>& out) const {
  gather(pixel, out);
}

uint64_t FragmentBuffer::split_crossings(std::vector<Fragment>& list) const {
  // Each split moves samples of a fragment behind a later one that is nearer there, so every
  // sample's fragments end up in depth order; a pathological pixel stops after kMaxSplits.
  constexpr uint64_t kMaxSplits = 4096;
  uint64_t splits = 0;
  for (size_t i = 0; i < list.size(); ++i) {
    for (size_t j = i + 1; j < list.size() && list[i].mask; ++j) {
      const Fragment& a = list[i];
      const Fragment& b = list[j];
      const Mask both = a.mask & b.mask;
      if (!both || b.front <= a.back) continue;  // b is nowhere nearer than a
      const Mask nearer = both & positive_mask(b.z - a.z, b.dzdx - a.dzdx, b.dzdy - a.dzdy);
      if (!nearer || splits >= kMaxSplits) continue;
      Fragment moved = a;
      moved.mask = nearer;
      list[i].mask &= ~nearer;
      list.insert(list.begin() + std::ptrdiff_t(j) + 1, moved);
      ++splits;
    }
  }
  std::erase_if(list, [](const Fragment& f) { return f.mask == 0; });
  return splits;
}

}  // namespace vsd::abuffer
