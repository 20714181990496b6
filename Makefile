# The two entry points of the README: `make run` (main job) and `make test` (whole suite).
.PHONY: deps build run test bench validate-long validate-averaged clean

deps:
	@./scripts/install-deps.sh

build: deps
	cmake --preset release
	cmake --build --preset release -j 2

run: build
	./build/sonodem validate

test: build
	ctest --preset release

bench: build
	./build/bench/sonodem_bench

# The averaged scheme against the resolved one: Table 1 in both conventions (the test), then the
# 333-particle volume side by side (minutes).
validate-averaged: build
	./build/tests/sonodem_validation --gtest_filter='Table1.AveragedSchemeWithinFivePercentOfResolved'
	./bench/averaged_vs_resolved.sh build/sonodem 0.2 paper

clean:
	rm -rf build build-debug out
