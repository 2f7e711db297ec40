# compliant_control — top-level entry points.
#   make demo    set up a fresh Debian 12 machine, build, run the simulated Frank pin insertion
#   make test    set up, build, run every test (unit, scenario, ROS; ASan+UBSan build of the unit and ROS
#                tests; ThreadSanitizer build of the runtime tests)
#   make bench   build and run the Google Benchmark suite
SHELL := /bin/bash
# ROS-era CMake modules (pulled in by kdl_parser) need Debian's python3, not a pyenv one first on PATH.
# The caller's PATH is kept for tests that must see what a user sees (tests/package_consumer).
export COMPLIANT_CALLER_PATH := $(PATH)
export PATH := /usr/bin:$(PATH)
BUILD ?= build
ASAN_BUILD ?= build-asan
TSAN_BUILD ?= build-tsan
JOBS ?= 2
# Ninja when it is there (make deps installs it): it schedules the two cores better than make's recursion.
GENERATOR := $(shell command -v ninja >/dev/null 2>&1 && echo -G Ninja)
CMAKE_FLAGS ?= $(GENERATOR) -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DCOMPLIANT_BUILD_TESTS=ON -DCOMPLIANT_BUILD_BENCH=ON -DCOMPLIANT_BUILD_SIM=ON -DCOMPLIANT_WERROR=ON

# Debian packages the build, the tests and the demo need: one list per layer in deps/*.txt
# (ros/debian-packages.txt adds ROS 1 when that layer is present).
DEB_PACKAGES := $(shell cat deps/*.txt $(wildcard ros/debian-packages.txt) | sed 's/\#.*//')

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: deps configure build test unit-test asan-test tsan-test bench demo clean

deps:
	@missing=$$(for p in $(DEB_PACKAGES); do dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "Installing:" $$missing; \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get update -qq && \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $$missing; \
	else echo "All Debian packages present."; fi

configure:
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j$(JOBS)

unit-test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS) --timeout 600

# ASan + UBSan build of the unit tests (label "unit") and of the ROS adapter's tests (label "ros": the
# adapter tests and the integration test, whose node runs instrumented); no benchmarks, no simulator scenarios.
asan-test:
	cmake -S . -B $(ASAN_BUILD) $(GENERATOR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOMPLIANT_SANITIZE=ON \
	  -DCOMPLIANT_BUILD_BENCH=OFF -DPython3_EXECUTABLE=/usr/bin/python3 -DCOMPLIANT_WERROR=ON
	cmake --build $(ASAN_BUILD) -j$(JOBS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j$(JOBS) -L '^(unit|ros)$$' --timeout 600

# ThreadSanitizer build of the runtime tests only (the threaded loop, the lock-free hand-overs): the libraries
# they link and the two test executables, no simulator, ROS, apps or benchmarks. halt_on_error: the first
# race fails the step.
TSAN_TESTS := tests/runtime/test_runtime tests/runtime/test_runtime_threaded
tsan-test:
	cmake -S . -B $(TSAN_BUILD) $(GENERATOR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOMPLIANT_SANITIZE_THREAD=ON \
	  -DCOMPLIANT_BUILD_BENCH=OFF -DCOMPLIANT_BUILD_SIM=OFF -DCOMPLIANT_BUILD_ROS=OFF \
	  -DPython3_EXECUTABLE=/usr/bin/python3 -DCOMPLIANT_WERROR=ON
	cmake --build $(TSAN_BUILD) -j$(JOBS) --target $(notdir $(TSAN_TESTS))
	cd $(TSAN_BUILD) && for t in $(TSAN_TESTS); do \
	  echo "== TSan: $$t"; TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 $$TSAN_OPTIONS" ./$$t || exit 1; \
	done

test: deps
	$(MAKE) unit-test
	$(MAKE) asan-test
	$(MAKE) tsan-test

bench: build
	./$(BUILD)/compliant_bench --benchmark_counters_tabular=true

# The main job: the simulated Frank inserts the pin ten times on each of DEMO_SEEDS realistic robots, with our
# controller and with the paper's (config/paper_code.yaml), and once on the ideal plant; prints the RMSE table
# beside the paper's real-robot figures. Plots of one run: compliant_sim run pin_insertion --out DIR.
DEMO_SEEDS ?= 8
demo: deps build
	sim/compare.sh $(BUILD) out/demo $(DEMO_SEEDS) pin_insertion
	/usr/bin/python3 tools/demo_table.py out/demo

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(TSAN_BUILD)
