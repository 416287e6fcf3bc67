#include "core/fingerprint.hpp"

#include <cstring>
#include <vector>

namespace vsd {

namespace {

// 64-bit words mixed with a multiply and an xor-shift (the finaliser of MurmurHash3): fast enough
// to hash a few million vertices in milliseconds.
class Hasher {
 public:
  void add(const void* data, size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (; bytes >= 8; p += 8, bytes -= 8) {
      uint64_t w;
      std::memcpy(&w, p, 8);
      mix(w);
    }
    uint64_t tail = 0;
    std::memcpy(&tail, p, bytes);
    mix(tail ^ (uint64_t(bytes) << 56));
  }
  template <class T>
  void add(const std::vector<T>& v) {
    add(uint64_t(v.size()));
    add(v.data(), v.size() * sizeof(T));
  }
  void add(uint64_t w) { mix(w); }
  uint64_t value() const { return h_; }

 private:
  void mix(uint64_t w) {
    h_ = (h_ ^ w) * 0xff51afd7ed558ccdULL;
    h_ ^= h_ >> 33;
  }
  uint64_t h_ = 0x9e3779b97f4a7c15ULL;
};

}  // namespace

uint64_t static_fingerprint(const Scene& scene) {
  Hasher h;
  const std::vector<int32_t> first = scene.first_face_ids();
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    if (obj.kind != Object::Kind::kMesh || obj.dynamic) continue;
    h.add(uint64_t(o));
    h.add(uint64_t(uint32_t(first[o])));
    h.add(&obj.transform, sizeof obj.transform);
    const Mesh& m = scene.meshes[obj.mesh];
    h.add(m.positions);
    h.add(m.indices);
    h.add(m.face_offsets);
  }
  return h.value();
}

}  // namespace vsd
