# fr-lio: top-level commands. `make demo` and `make test` do all set-up themselves.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
CMAKE := cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 $(CMAKE_FLAGS)

.PHONY: setup configure build test test-slow bench demo regression accuracy tsan fuzz-smoke format clean

setup:
	@bash scripts/setup.sh

configure: setup
	@$(CMAKE) > $(BUILD_DIR).configure.log 2>&1 || (cat $(BUILD_DIR).configure.log; exit 1)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The default suite: everything except tests labelled `slow` (soaks, long fuzzing), then the
# runtime and flight tests under ThreadSanitizer (`make tsan`: about 4 min from a clean clone).
test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) -LE slow
	$(MAKE) --no-print-directory tsan

# Slow suites, runnable by name: `make test-slow` or `ctest -R <name>` in build/.
test-slow: build
	cd $(BUILD_DIR) && ctest --output-on-failure -L slow

bench: build
	bash scripts/run_benchmarks.sh $(BUILD_DIR)

# Builds only what the experiments need — the frlio binary without tests, benches, DDS and ROS 1,
# as a unity build (half the compile time on 2 cores) in its own directory — then runs them.
DEMO_BUILD_DIR ?= build-demo
demo: setup
	@cmake -S . -B $(DEMO_BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 \
	  -DFRLIO_BUILD_TESTS=OFF -DFRLIO_BUILD_BENCH=OFF -DFRLIO_WITH_DDS=OFF -DFRLIO_WITH_ROS1=OFF \
	  -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=16 $(CMAKE_FLAGS) \
	  > $(DEMO_BUILD_DIR).configure.log 2>&1 || (cat $(DEMO_BUILD_DIR).configure.log; exit 1)
	cmake --build $(DEMO_BUILD_DIR) -j $(JOBS) --target frlio
	bash scripts/demo.sh $(DEMO_BUILD_DIR)

# The demo, then its targets (scripts/check_targets.py): fails when accuracy, rate, latency or
# dropout behaviour regress. The timing rows depend on the machine.
regression: demo
	python3 scripts/check_targets.py results/demo

# The estimator's accuracy table (every scene x trajectory x IMU unit x LiDAR rate) into
# results/accuracy/table.md; ACC_DURATION / ACC_JOBS etc. in scripts/accuracy_table.sh.
accuracy: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) --target frlio
	bash scripts/accuracy_table.sh $(BUILD_DIR)

# Runtime tests under ThreadSanitizer.
tsan: setup
	cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFRLIO_SANITIZER=thread -DFRLIO_BUILD_BENCH=OFF -DPython3_EXECUTABLE=/usr/bin/python3 > build-tsan.configure.log 2>&1 || (cat build-tsan.configure.log; exit 1)
	cmake --build build-tsan -j $(JOBS) --target frlio_runtime_tests frlio_flight_tests
	TSAN_OPTIONS=halt_on_error=1 build-tsan/tests/runtime/frlio_runtime_tests
	TSAN_OPTIONS=halt_on_error=1 build-tsan/tests/flight/frlio_flight_tests

# Short libFuzzer runs of every parser (clang from Debian).
fuzz-smoke: setup
	CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFRLIO_FUZZ=ON -DFRLIO_BUILD_BENCH=OFF -DFRLIO_WITH_DDS=OFF -DPython3_EXECUTABLE=/usr/bin/python3 > build-fuzz.configure.log 2>&1 || (cat build-fuzz.configure.log; exit 1)
	cmake --build build-fuzz -j $(JOBS) --target fuzz_targets
	bash scripts/fuzz_smoke.sh build-fuzz

format:
	git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

clean:
	rm -rf $(BUILD_DIR) $(DEMO_BUILD_DIR) build-tsan build-fuzz
