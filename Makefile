# The two entry points of the README: `make run` (main job) and `make test` (whole suite).
.PHONY: deps build run test test-asan fuzz-long bench validate-long clean

deps:
	@./scripts/install-deps.sh

build: deps
	cmake --preset release
	cmake --build --preset release -j 2

run: build
	./build/sonodem validate

test: build
	ctest --preset release

# The unit tests under AddressSanitizer and UndefinedBehaviorSanitizer (CI runs this too).
test-asan: deps
	cmake --preset asan
	cmake --build --preset asan -j 2
	ctest --preset asan

# The fuzzer of the test suite with 20000 inputs and another seed (about ten times as long).
fuzz-long: build
	/usr/bin/python3 tests/fuzz/fuzz_cli.py build/sonodem --iterations 20000 --seed 11 --jobs 2

bench: build
	./build/bench/sonodem_bench

clean:
	rm -rf build build-asan out
