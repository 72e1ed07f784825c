# Talus: the two commands of the quick start are `make demo` and `make test`.
# Everything else is for developers. Each target installs what is missing first.
JOBS    ?= 2
BUILD   ?= build
ASAN    ?= build-asan
PYTHON  ?= /usr/bin/python3
CMAKE_FLAGS ?=

.PHONY: all deps build asan test test-fast demo validate bench format format-check clean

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

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

format-check:
	clang-format --dry-run --Werror $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) $(ASAN)
