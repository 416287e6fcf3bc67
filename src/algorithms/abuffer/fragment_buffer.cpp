#include "algorithms/abuffer/fragment_buffer.hpp"

#include <algorithm>
#include <limits>

namespace vsd::abuffer {

void FragmentBuffer::reset(size_t pixels, std::span<const float> opacity) {
  pixels_.assign(pixels, Fragment{});
  pool_.clear();
  free_.clear();
  opacity_ = opacity;
}

void FragmentBuffer::gather(size_t pixel, std::vector<Fragment>& out,
                            std::vector<int32_t>* slots) const {
  out.clear();
  if (slots) slots->clear();
  const Fragment& h = pixels_[pixel];
  if (h.mask == 0) return;
  out.push_back(h);
  for (int32_t i = h.next; i >= 0; i = pool_[size_t(i)].next) {
    out.push_back(pool_[size_t(i)]);
    if (slots) slots->push_back(i);
  }
}

void FragmentBuffer::store(size_t pixel, const std::vector<Fragment>& list,
                           std::vector<int32_t>& slots) {
  // The pool slots the pixel had, then free ones, then new ones; those left over are freed.
  // Links are written once the slot after is known (the pool may grow meanwhile).
  size_t used = 0;
  int32_t previous = -1;  // the pool slot written last, -1: the pixel's own record
  for (size_t k = 0; k < list.size(); ++k) {
    if (k == 0) {
      pixels_[pixel] = list[0];
      pixels_[pixel].next = -1;
      continue;
    }
    int32_t slot;
    if (used < slots.size()) {
      slot = slots[used++];
    } else if (!free_.empty()) {
      slot = free_.back(), free_.pop_back();
    } else {
      slot = int32_t(pool_.size());
      pool_.emplace_back();
    }
    (previous < 0 ? pixels_[pixel] : pool_[size_t(previous)]).next = slot;
    pool_[size_t(slot)] = list[k];
    pool_[size_t(slot)].next = -1;
    previous = slot;
  }
  if (list.empty()) pixels_[pixel] = Fragment{};
  free_.insert(free_.end(), slots.begin() + std::ptrdiff_t(used), slots.end());
}

void FragmentBuffer::insert(size_t pixel, const Fragment& f, InsertCounts& counts) {
  ++counts.inserted;
  Fragment& h = pixels_[pixel];
  if (h.mask == 0) {  // empty: a plain entry
    h = f;
    h.next = -1;
    return;
  }
  const bool f_covers = f.mask == kFullMask && opaque(f.face);
  if (h.next < 0 && h.mask == kFullMask && opaque(h.face)) {  // a plain entry
    if (f.front < h.back) {
      ++counts.hidden;
      return;
    }
    if (f_covers && f.back > h.front) {
      h = f;
      h.next = -1;
      ++counts.hidden;
      return;
    }
  }
  gather(pixel, list_, &slots_);
  // A fragment of the same face with samples apart from this one's: one fragment of both.
  bool merged = false;
  for (Fragment& g : list_) {
    if (g.face == f.face && !(g.mask & f.mask)) {
      g.mask |= f.mask;
      g.front = std::max(g.front, f.front), g.back = std::min(g.back, f.back);
      merged = true;
      ++counts.merges;
      break;
    }
  }
  if (!merged) {
    const auto at = std::find_if(list_.begin(), list_.end(),
                                 [&](const Fragment& g) { return g.front < f.front; });
    list_.insert(at, f);
  }
  if (merged) {  // the merged fragment's front may have moved
    std::stable_sort(list_.begin(), list_.end(),
                     [](const Fragment& a, const Fragment& b) { return a.front > b.front; });
  }
  // Front to back: a fragment wholly behind opaque fragments that cover all its samples is hidden
  // (cover: their samples; cover_back: the farthest of their depths).
  Mask cover = 0;
  float cover_back = std::numeric_limits<float>::infinity();
  size_t kept = 0;
  for (size_t k = 0; k < list_.size(); ++k) {
    const Fragment& g = list_[k];
    if (cover && g.front < cover_back && !(g.mask & ~cover)) {
      ++counts.hidden;
      continue;
    }
    if (opaque(g.face)) cover |= g.mask, cover_back = std::min(cover_back, g.back);
    list_[kept++] = g;
  }
  list_.resize(kept);
  store(pixel, list_, slots_);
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
