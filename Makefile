# The two commands of the README. `make run` installs what is missing, builds, and opens Capriccio
# on the built-in sample; `make test` builds and runs the whole suite. CI (CI=true) builds with
# warnings as errors.
PRESET ?= $(if $(CI),ci,default)
BUILD_DIR := $(if $(filter ci,$(PRESET)),build-ci,$(if $(filter debug,$(PRESET)),build-debug,build))
# The project's own city model (samples/models/city.obj), rendered by the converter at build time.
SAMPLE := $(BUILD_DIR)/samples/models/city.epix.exr

.PHONY: deps configure build run test test-asan fuzz fuzz-smoke gallery bench format clean

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake --preset $(PRESET)

build: configure
	cmake --build --preset $(PRESET)

$(SAMPLE): build
	cmake --build --preset $(PRESET) --target render_samples

# Opens the application on the sample; without a display it describes the sample instead.
run: build $(SAMPLE)
	$(BUILD_DIR)/capriccio info $(SAMPLE)
	@if [ -n "$$DISPLAY$$WAYLAND_DISPLAY" ]; then $(BUILD_DIR)/capriccio-app $(SAMPLE); \
	else echo "no display: run $(BUILD_DIR)/capriccio-app $(SAMPLE) on a desktop"; fi

# In CI (CI set), or with SANITIZE=1, the suite runs once more under the sanitizers, and each
# fuzz target briefly (see docs/reliability.md).
test: build
	ctest --preset $(PRESET) -j2
	$(if $(or $(SANITIZE),$(CI)),$(MAKE) --no-print-directory test-asan fuzz-smoke)

# A second pass of the suite: AddressSanitizer + UndefinedBehaviorSanitizer, zero reports
# (options in CMakePresets.json, leak suppressions in tests/sanitizers/lsan.supp).
test-asan:
	cmake --preset asan
	cmake --build --preset asan
	ctest --preset asan -j2

# Runs every fuzz target for FUZZ_SECONDS (corpora under build-fuzz/corpus); CI runs each for a
# few seconds (fuzz-smoke). See docs/reliability.md.
FUZZ_SECONDS ?= 60
fuzz:
	cmake --preset fuzz
	cmake --build --preset fuzz
	bash scripts/fuzz.sh build-fuzz/tests/fuzz build-fuzz/corpus $(FUZZ_SECONDS)

# The fuzz targets of the sanitizer build (built by test-asan), a few seconds each.
fuzz-smoke:
	bash scripts/fuzz.sh build-asan/tests/fuzz build-fuzz/corpus $(or $(FUZZ_SMOKE_SECONDS),5)

gallery: build
	bash scripts/make-gallery.sh $(BUILD_DIR)
	bash scripts/make-walkthrough.sh $(BUILD_DIR)

# The benchmark suite beside its peers; writes docs/performance.md and its plot (scripts/bench.sh).
bench: build
	bash scripts/bench.sh $(BUILD_DIR)

format:
	clang-format -i $$(find include src tests -name '*.cpp' -o -name '*.h')

clean:
	rm -rf build build-ci build-debug build-asan build-fuzz
