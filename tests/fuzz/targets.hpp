// The fuzz targets: each takes any bytes and must return or throw vsd::Error, never crash, hang or
// take memory out of proportion to the input. The same entry points run under libFuzzer
// (libfuzzer_main.cpp, `make fuzz`) and replay the corpus in the unit tests (fuzz_corpus_test.cpp).
#pragma once

#include <span>
#include <string_view>

namespace vsd::fuzz {

struct Target {
  std::string_view name;  // also the folder of its seeds (corpus/NAME) and dictionary (NAME.dict)
  void (*run)(std::string_view bytes);
};

std::span<const Target> targets();
const Target* find_target(std::string_view name);

// Runs `bytes` through `target`, swallowing the vsd::Error a bad input is meant to give. Anything
// else (another exception, a crash) is a bug and escapes.
void run_one(const Target& target, std::string_view bytes);

}  // namespace vsd::fuzz
