# Talus: the two commands of the quick start are `make demo` and `make test`.
# Everything else is for developers. Each target installs what is missing first.
JOBS    ?= 2
BUILD   ?= build
ASAN    ?= build-asan
PYTHON  ?= /usr/bin/python3
CMAKE_FLAGS ?=

.PHONY: all deps build asan test test-fast demo validate bench format format-check clean fuzz

all: build

deps:
	@scripts/install-deps

$(BUILD)/build.ninja: | deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: deps $(BUILD)/build.ninja
	ninja -C $(BUILD) -j $(JOBS)

$(ASAN)/build.ninja: | deps
	cmake -S . -B $(ASAN) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTALUS_SANITIZE=ON

asan: deps $(ASAN)/build.ninja
	ninja -C $(ASAN) -j $(JOBS)

# The whole suite: unit, verification (physics against references) and CLI tests on the release
# build, then the unit tests and short cases again under AddressSanitizer + UBSan.
test: build asan
	ctest --test-dir $(BUILD) -j $(JOBS) --output-on-failure
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --test-dir $(ASAN) -j $(JOBS) --output-on-failure -L 'unit|short'

test-fast: build
	ctest --test-dir $(BUILD) -j $(JOBS) --output-on-failure -L 'unit|short'

# Runs the paper's two fluid cases and draws the figures into results/demo/.
demo: build
	scripts/demo.sh $(BUILD)/talus results/demo

validate: build
	scripts/validate.sh $(BUILD)/talus results/validate

bench: build
	scripts/bench.sh $(BUILD) docs/performance.md

# Fuzzes the case reader (fuzz/case_reader_fuzz.cpp) with libFuzzer + ASan + UBSan for
# FUZZ_SECONDS (default 600) in build-fuzz/, on a corpus seeded from cases/ and tests/cli/bad-cases/.
# Crashing inputs land in build-fuzz/crashes/; copy each into tests/cli/bad-cases/ once fixed.
fuzz:
	@scripts/install-deps fuzz
	cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
	  -DTALUS_FUZZ=ON -DTALUS_BENCH=OFF
	ninja -C build-fuzz -j $(JOBS) case_reader_fuzz
	mkdir -p build-fuzz/corpus build-fuzz/seed build-fuzz/crashes
	for f in $$(find cases tests/cli/bad-cases fuzz/seeds -type f \( -name '*.yaml' -o -name '*.seed' \) \
	    2>/dev/null); do cp "$$f" "build-fuzz/seed/$$(echo "$$f" | tr / _)"; done
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  build-fuzz/case_reader_fuzz -max_total_time=$(or $(FUZZ_SECONDS),600) -timeout=10 \
	  -rss_limit_mb=2048 -max_len=8192 -dict=fuzz/case_reader.dict -print_final_stats=1 \
	  -artifact_prefix=build-fuzz/crashes/ build-fuzz/corpus build-fuzz/seed

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

format-check:
	clang-format --dry-run --Werror $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) $(ASAN)
