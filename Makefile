# vsd: `make demo` (set up, build, render the default scene) and `make test` (set up, build, test).
BUILD      ?= build
BUILD_ASAN ?= build-asan
BUILD_TSAN ?= build-tsan
BUILD_FUZZ ?= build-fuzz
FUZZ_SECONDS ?= 300
FUZZ_TARGETS ?= $(notdir $(wildcard tests/fuzz/corpus/*))
JOBS       ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps build demo test test-asan test-tsan fuzz-build test-fuzz fuzz bench install format \
        clean

all: build

deps:
	@bash scripts/deps.sh

$(BUILD)/build.ninja:
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: deps $(BUILD)/build.ninja
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/bin/vsd render --out vsd.png
	@echo "demo: wrote vsd.png"

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)
	$(MAKE) --no-print-directory test-fuzz

# The same tests under AddressSanitizer + UndefinedBehaviorSanitizer, in a separate build folder.
test-asan: deps
	cmake -S . -B $(BUILD_ASAN) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVSD_SANITIZE=ON \
	  -DVSD_BUILD_BENCH=OFF $(CMAKE_FLAGS)
	cmake --build $(BUILD_ASAN) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp \
	  UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir $(BUILD_ASAN) --output-on-failure -j $(JOBS)

# ThreadSanitizer on the tests of threaded code only (tests/CMakeLists.txt), in its own folder,
# linked with a oneTBB instrumented too (built once from Debian's source by scripts/tbb-tsan.sh).
test-tsan: deps
	tbb=$$(bash scripts/tbb-tsan.sh) && \
	cmake -S . -B $(BUILD_TSAN) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVSD_TSAN=ON \
	  -DVSD_BUILD_BENCH=OFF -DTBB_DIR=$$tbb/lib/cmake/TBB $(CMAKE_FLAGS)
	cmake --build $(BUILD_TSAN) -j $(JOBS) --target vsd_tsan_tests vsd_tsan_canary
	ctest --test-dir $(BUILD_TSAN) --output-on-failure -j $(JOBS)

# libFuzzer (clang): only the fuzz targets, in their own folder (docs/testing.md).
$(BUILD_FUZZ)/build.ninja:
	CC=clang CXX=clang++ cmake -S . -B $(BUILD_FUZZ) -G Ninja -DCMAKE_BUILD_TYPE=Release \
	  -DVSD_FUZZ=ON $(CMAKE_FLAGS)

fuzz-build: deps $(BUILD_FUZZ)/build.ninja
	cmake --build $(BUILD_FUZZ) -j $(JOBS)

# The short run: each target replays its corpus and mutates for a few seconds.
test-fuzz: fuzz-build
	ctest --test-dir $(BUILD_FUZZ) --output-on-failure -j $(JOBS)

# The long run: FUZZ_SECONDS per target, one after another; new inputs and crashes stay in
# $(BUILD_FUZZ)/fuzz/NAME/.
fuzz: fuzz-build
	@failed=""; for t in $(FUZZ_TARGETS); do \
	  tests/fuzz/run.sh $(BUILD_FUZZ)/bin $$t $(FUZZ_SECONDS) $(BUILD_FUZZ)/fuzz || failed="$$failed $$t"; \
	done; if [ -n "$$failed" ]; then echo "fuzz: failed:$$failed (see $(BUILD_FUZZ)/fuzz/)"; exit 1; fi

bench: build
	bash scripts/bench.sh $(BUILD)

install: build
	cmake --install $(BUILD) --prefix $(or $(PREFIX),/usr/local)

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) $(BUILD_ASAN) $(BUILD_TSAN) $(BUILD_FUZZ)
