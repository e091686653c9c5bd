# The two commands of the README. `make run` installs what is missing, builds, and opens Capriccio
# on the built-in sample; `make test` builds and runs the whole suite. CI (CI=true) builds with
# warnings as errors.
PRESET ?= $(if $(CI),ci,default)
BUILD_DIR := $(if $(filter ci,$(PRESET)),build-ci,$(if $(filter debug,$(PRESET)),build-debug,build))
SAMPLE := $(BUILD_DIR)/samples/city.epix.exr

.PHONY: deps configure build run test gallery format clean

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake --preset $(PRESET)

build: configure
	cmake --build --preset $(PRESET)

$(SAMPLE): build
	mkdir -p $(dir $(SAMPLE))
	$(BUILD_DIR)/capriccio sample city -o $(SAMPLE)

# Opens the application on the sample; without a display it describes the sample instead.
run: build $(SAMPLE)
	$(BUILD_DIR)/capriccio info $(SAMPLE)
	@if [ -n "$$DISPLAY$$WAYLAND_DISPLAY" ]; then $(BUILD_DIR)/capriccio-app $(SAMPLE); \
	else echo "no display: run $(BUILD_DIR)/capriccio-app $(SAMPLE) on a desktop"; fi

test: build
	ctest --preset $(PRESET) -j2

gallery: build
	bash scripts/make-gallery.sh $(BUILD_DIR)
	bash scripts/make-walkthrough.sh $(BUILD_DIR)

format:
	clang-format -i $$(find include src tests -name '*.cpp' -o -name '*.h')

clean:
	rm -rf build build-ci build-debug
