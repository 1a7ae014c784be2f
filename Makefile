# A thin convenience layer over CMake. Everything real lives in CMakeLists.txt.
#
#   make                 build into $(BUILD_DIR) (the CLI is $(BUILD_DIR)/gltfanim)
#   make demo            build, then run `gltfanim demo` (it writes its files into $(BUILD_DIR))
#   make test            build, then run the whole suite through ctest
#   make sanitize        ASan+UBSan build in $(ASAN_BUILD_DIR), then ctest (without `web`: the browser
#                        runs the wasm build, which no native sanitizer instruments)
#   make fuzz            build the libFuzzer targets (clang-14) and run each for $(FUZZ_SECONDS) s
#   make consumers       build tests/consumer via add_subdirectory, find_package and pkg-config
#   make bench           build the benchmarks and run each (arguments: BENCH_ARGS_<name>)
#   make web             build the WebAssembly viewer into $(WEB_DIR) with emscripten (docs/WEB.md)
#   make web-bench       make web, then print sample + world ns per node in headless Chromium and native
#   make install         cmake --install into $(PREFIX) (DESTDIR is honoured)
#   make clean           remove the build folders
#
# Variables: BUILD_DIR, CMAKE_FLAGS (e.g. CMAKE_FLAGS=-DGA_WERROR=ON), JOBS, PREFIX, DESTDIR,
# ASAN_BUILD_DIR, FUZZ_DIR, FUZZ_SECONDS, APT_UPDATE, BENCH_ARGS_<name>, WEB_DIR.
#
# Building first checks the Debian packages below (dpkg-query). Missing ones are installed with apt-get
# when running as root; otherwise the exact apt-get command is printed and make stops.

MAKEFLAGS += --no-print-directory

BUILD_DIR ?= build
WEB_DIR ?= $(BUILD_DIR)/web
ASAN_BUILD_DIR ?= build-asan
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 10
CMAKE_FLAGS ?=
PREFIX ?= /usr/local
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE ?= cmake
CTEST ?= ctest

# Build and test dependencies (libjsmn-dev: the CLI's scenario reader in tools/cli_play.c; g++: the
# header's C++ compile check; python3: test scripts).
DEPS := cmake make gcc g++ pkg-config libjsmn-dev libmeshoptimizer-dev libcmocka-dev python3
FUZZ_DEPS := clang-14 libclang-rt-14-dev
# tests/cli_plot.sh checks the SVGs of `gltfanim plot` and `demo`: xmllint (valid XML) and rsvg-convert
# (renders to PNG); without them it is skipped (exit 77), so CI installs both.
PLOT_TEST_DEPS := librsvg2-bin libxml2-utils
# The web viewer: emscripten 3.1.6 (with its node-acorn, clang-14, lld-14, binaryen) builds it;
# chromium runs its tests headless.
WEB_DEPS := emscripten chromium
CI_DEPS := $(DEPS) $(FUZZ_DEPS) $(WEB_DEPS) $(PLOT_TEST_DEPS) valgrind clang-format-14
APT_UPDATE ?= apt-get update

.PHONY: all build configure deps deps-fuzz deps-ci deps-web demo test sanitize fuzz consumers bench web web-bench install clean

all: build

# $(call ensure_packages,PACKAGES): install the missing ones (root) or print the command and fail.
define ensure_packages
	@if ! command -v dpkg-query >/dev/null 2>&1; then \
	    echo "note: dpkg-query not found; not checking for the packages: $(1)"; exit 0; \
	fi; \
	missing=""; \
	for p in $(1); do \
	    dpkg-query -W -f='$${db:Status-Status}' "$$p" 2>/dev/null | grep -qx installed || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	    if [ "$$(id -u)" = 0 ]; then \
	        echo "Installing missing packages:$$missing"; \
	        $(APT_UPDATE) && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $$missing; \
	    else \
	        echo "error: missing Debian packages:$$missing" >&2; \
	        echo "Install them with:" >&2; \
	        echo "  sudo apt-get update && sudo apt-get install -y$$missing" >&2; \
	        exit 1; \
	    fi; \
	fi
endef

deps:
	$(call ensure_packages,$(DEPS))

deps-fuzz:
	$(call ensure_packages,$(DEPS) $(FUZZ_DEPS))

deps-ci:
	$(call ensure_packages,$(CI_DEPS))

deps-web:
	$(call ensure_packages,$(WEB_DEPS))

# Configuring is cheap when the cache exists, so it runs every time: new CMAKE_FLAGS take effect.
configure: deps
	$(CMAKE) -S . -B $(BUILD_DIR) $(CMAKE_FLAGS)

build: configure
	$(CMAKE) --build $(BUILD_DIR) -j $(JOBS)

demo: build
	$(BUILD_DIR)/gltfanim demo --out $(BUILD_DIR)

# The SVG checks' two small tools are installed too, so `make test` runs cli_plot instead of skipping
# it; the browser test needs the large WEB_DEPS (make deps-web or deps-ci) and skips without them.
test: build
	$(call ensure_packages,$(PLOT_TEST_DEPS))
	$(CTEST) --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

sanitize: deps
	$(CMAKE) -S . -B $(ASAN_BUILD_DIR) -DCMAKE_BUILD_TYPE=Debug -DGA_SANITIZE=ON $(CMAKE_FLAGS)
	$(CMAKE) --build $(ASAN_BUILD_DIR) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	    $(CTEST) --test-dir $(ASAN_BUILD_DIR) --output-on-failure -j $(JOBS) -E '^web$$'

fuzz: deps-fuzz
	FUZZ_SECONDS=$(FUZZ_SECONDS) ./fuzz/run.sh $(FUZZ_DIR)

consumers: deps
	tests/consumers.sh

# Each bench/NAME.c runs as $(BUILD_DIR)/bench/bench_NAME $(BENCH_ARGS_NAME).
BENCHES = $(patsubst bench/%.c,%,$(wildcard bench/*.c))
BENCH_ASSETS = $(BUILD_DIR)/bench-assets
BENCH_ARGS_load ?= --generate $(BENCH_ASSETS)

define run_bench
	$(BUILD_DIR)/bench/bench_$(1) $(BENCH_ARGS_$(1))

endef

bench: build
	mkdir -p $(BENCH_ASSETS)
	$(foreach b,$(BENCHES),$(call run_bench,$(b)))

# The viewer is built by web/build.sh (emcc over the library sources and web/viewer_api.c), not by
# CMake: it needs no native toolchain and its objects are kept in $(WEB_DIR)/obj.
web: deps-web
	web/build.sh $(WEB_DIR)

web-bench: web build
	web/bench.sh $(WEB_DIR) $(BUILD_DIR)

install: build
	DESTDIR="$(DESTDIR)" $(CMAKE) --install $(BUILD_DIR) --prefix $(PREFIX)

clean:
	rm -rf $(BUILD_DIR) $(ASAN_BUILD_DIR) $(FUZZ_DIR)
