// libFuzzer's entry for every target: one binary, vsd_fuzz, installed as fuzz_NAME links; the
// name it is called by picks the target (so libFuzzer's own re-runs of argv[0] keep it).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "targets.hpp"

namespace {
const vsd::fuzz::Target* target = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  std::string name = *argc > 0 ? (*argv)[0] : "";
  name = name.substr(name.find_last_of('/') + 1);
  if (name.starts_with("fuzz_")) target = vsd::fuzz::find_target(name.substr(5));
  if (!target) {
    std::fprintf(stderr, "vsd_fuzz: run me as fuzz_NAME, NAME one of:");
    for (const auto& t : vsd::fuzz::targets())
      std::fprintf(stderr, " %.*s", int(t.name.size()), t.name.data());
    std::fprintf(stderr, "\n");
    std::exit(2);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vsd::fuzz::run_one(*target, {reinterpret_cast<const char*>(data), size});
  return 0;
}
