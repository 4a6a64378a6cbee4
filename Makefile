# Two commands take a fresh Debian 12 machine to a result:
#   make run    install missing packages, build (Release), run the default simulation
#   make test   install missing packages, build, run the test suite (ctest, without the 'long' label)
BUILD  ?= build
JOBS   ?= $(shell nproc)
OUTPUT ?= output
CTEST_ARGS ?=

.PHONY: all deps configure run test test-long bench format clean

all: configure
	cmake --build $(BUILD) --target musculus -j $(JOBS)

deps:
	@bash scripts/install-deps.sh

configure: deps
	@[ -f $(BUILD)/build.ninja ] || cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null

run: all
	@bash scripts/run-default.sh $(BUILD) $(OUTPUT)

test: configure
	cmake --build $(BUILD) -j $(JOBS)
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE long $(CTEST_ARGS)

test-long: configure
	cmake --build $(BUILD) -j $(JOBS)
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L long $(CTEST_ARGS)

bench: configure
	cmake --build $(BUILD) -j $(JOBS)
	@bash bench/run.sh $(BUILD)

format:
	@command -v clang-format >/dev/null || bash scripts/install-deps.sh
	git ls-files -co --exclude-standard '*.cc' '*.h' | xargs clang-format -i

clean:
	rm -rf $(BUILD)
