# The two entry points of the README: `make run` (main job) and `make test` (whole suite).
.PHONY: deps build run test bench validate-long validate-streaming clean

deps:
	@./scripts/install-deps.sh

build: deps
	cmake --preset release
	cmake --build --preset release -j 2

run: build
	./build/sonodem validate

test: build
	ctest --preset release

validate-streaming: build
	./build/tests/sonodem_streaming_validation

bench: build
	./build/bench/sonodem_bench

clean:
	rm -rf build build-debug out
