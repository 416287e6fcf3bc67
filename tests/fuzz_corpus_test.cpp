// The fuzz corpus as a regression test in every build, with or without clang: each seed
// (tests/fuzz/corpus/NAME) and each input a fuzzer once broke a reader with
// (tests/fuzz/regressions/NAME) goes through target NAME's entry point again, which must return or
// throw vsd::Error, never crash or hang.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz/targets.hpp"

namespace vsd::fuzz {
namespace {

const std::filesystem::path kFuzzDir = std::filesystem::path(VSD_SOURCE_DIR) / "tests" / "fuzz";

std::vector<std::filesystem::path> inputs_of(const std::string& name) {
  std::vector<std::filesystem::path> files;
  for (const char* kind : {"corpus", "regressions"}) {
    const auto dir = kFuzzDir / kind / name;
    if (!std::filesystem::is_directory(dir)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      files.push_back(entry.path());
  }
  return files;
}

std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class FuzzCorpus : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzCorpus, EveryInputReturnsOrThrowsAVsdError) {
  const Target* target = find_target(GetParam());
  ASSERT_NE(target, nullptr);
  const auto files = inputs_of(GetParam());
  ASSERT_FALSE(files.empty()) << "no seeds in " << (kFuzzDir / "corpus" / GetParam());
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const auto start = std::chrono::steady_clock::now();
    run_one(*target, read_bytes(file));
    // libFuzzer calls 10 s a hang (tests/fuzz/run.sh); a seed should be far quicker.
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  }
}

std::vector<std::string> target_names() {
  std::vector<std::string> names;
  for (const Target& t : targets()) names.emplace_back(t.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzCorpus, ::testing::ValuesIn(target_names()),
                         [](const auto& p) { return p.param; });

// CMake makes a fuzzer of each corpus folder: each must name a target, and each target needs seeds.
TEST(FuzzCorpus, FoldersAndTargetsMatch) {
  for (const char* kind : {"corpus", "regressions"}) {
    if (!std::filesystem::is_directory(kFuzzDir / kind)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(kFuzzDir / kind)) {
      EXPECT_NE(find_target(entry.path().filename().string()), nullptr)
          << entry.path() << " names no target in tests/fuzz/targets.cpp";
    }
  }
  for (const Target& t : targets()) {
    EXPECT_TRUE(std::filesystem::is_directory(kFuzzDir / "corpus" / std::string(t.name)))
        << "target " << t.name << " has no tests/fuzz/corpus/" << t.name;
  }
}

}  // namespace
}  // namespace vsd::fuzz
