// Copies that bypass the cache: for big arrays written now and read only much later (the
// rasteriser's binned triangle records, tens of megabytes a frame), where ordinary stores first
// read every line they write (a read for ownership) and evict data still in use. x86-64's
// non-temporal stores where the compiler has SSE2, plain copies elsewhere.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace vsd {

// *to = from, streamed past the cache when `to` is 16-byte aligned (T's size a multiple of 16).
template <class T>
inline void stream_store(T* to, const T& from) {
  static_assert(std::is_trivially_copyable_v<T>);
#if defined(__SSE2__)
  if constexpr (sizeof(T) % 16 == 0) {
    if (reinterpret_cast<uintptr_t>(to) % 16 == 0) {
      auto* out = reinterpret_cast<__m128i*>(to);
      const auto* in = reinterpret_cast<const char*>(&from);
      for (size_t k = 0; k < sizeof(T) / 16; ++k)
        _mm_stream_si128(out + k, _mm_loadu_si128(reinterpret_cast<const __m128i*>(in) + k));
      return;
    }
  }
#endif
  std::memcpy(static_cast<void*>(to), &from, sizeof(T));
}

// Orders the streamed stores before the stores after it: call before another thread reads them.
inline void stream_fence() {
#if defined(__SSE2__)
  _mm_sfence();
#endif
}

}  // namespace vsd
