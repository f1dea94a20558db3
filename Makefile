# Developer shortcuts over CMake. A fresh machine starts with ./run.sh (installs packages).
BUILD      ?= build
BUILD_FUZZ ?= build-fuzz
JOBS       ?= 2
FUZZ_SECONDS ?= 20
CMAKE_FLAGS ?=

.PHONY: all build demo test test-unit test-fuzz validation asan tsan stress clean

all: build

build:
	cmake -S . -B $(BUILD) -DROTYRE_WERROR=ON $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j$(JOBS)

demo: build
	@mkdir -p out
	$(BUILD)/cli/rotyre check-tyre data/tyres/205_55R16.tir
	OPENBLAS_NUM_THREADS=1 $(BUILD)/cli/rotyre demo --out out/demo

test: test-unit test-fuzz

test-unit: build
	OPENBLAS_NUM_THREADS=1 ctest --test-dir $(BUILD) --output-on-failure --no-tests=error -LE "fuzz|validation|stress" -j$(JOBS)

test-fuzz:
	cmake -S . -B $(BUILD_FUZZ) -DCMAKE_C_COMPILER=clang -DROTYRE_FUZZ=ON -DROTYRE_WERROR=ON \
	      -DROTYRE_TESTS=ON -DROTYRE_FUZZ_SECONDS=$(FUZZ_SECONDS)
	cmake --build $(BUILD_FUZZ) -j$(JOBS) --target rotyre_fuzzers
	OPENBLAS_NUM_THREADS=1 ctest --test-dir $(BUILD_FUZZ) --output-on-failure --no-tests=error -L fuzz

asan:
	cmake -S . -B build-asan -DROTYRE_WERROR=ON -DROTYRE_SANITIZE=ON
	cmake --build build-asan -j$(JOBS)
	OPENBLAS_NUM_THREADS=1 ctest --test-dir build-asan --output-on-failure --no-tests=error -LE "fuzz|validation|stress" -j$(JOBS)

# ThreadSanitizer: the tests that run tyres on several threads (STI hosts, the stress test)
tsan:
	cmake -S . -B build-tsan -DROTYRE_WERROR=ON -DROTYRE_TSAN=ON -DROTYRE_FORTRAN_TESTS=OFF
	cmake --build build-tsan -j$(JOBS)
	OPENBLAS_NUM_THREADS=1 TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" ctest --test-dir build-tsan \
	    --output-on-failure --no-tests=error -R "test_sti_(threads|multi|stress_iso|stress_modal|stress_random)$$" -j$(JOBS)

# issue 21's thread acceptance: 4 threads x 4 tyres x 40 cycles, 20 runs in a row (hours)
stress: build
	OPENBLAS_NUM_THREADS=1 ctest --test-dir $(BUILD) --output-on-failure --no-tests=error -L stress

# the validation tests, then docs/validation.md from the comparisons on the shipped mesh (hours);
# the report is written even when a test fails, and the target fails after it
validation: build
	status=0; OPENBLAS_NUM_THREADS=1 $(BUILD)/cli/rotyre demo --validation --resume --coarse data/tyres/205_55R16.tir \
	    --out docs/validation --report docs/validation.md || status=1; \
	OPENBLAS_NUM_THREADS=1 ctest --test-dir $(BUILD) --output-on-failure --no-tests=error -L validation || status=1; \
	exit $$status

clean:
	rm -rf $(BUILD) $(BUILD_FUZZ) build-asan build-tsan
