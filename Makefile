# The two entry points of the README: `make run` (main job) and `make test` (whole suite);
# `make python` installs the sonodem Python package for Debian's /usr/bin/python3.
.PHONY: deps build run test bench python python-uninstall validate-streaming validate-averaged test-asan fuzz-long mpi test-mpi clean

deps:
	@./scripts/install-deps.sh

build: deps
	cmake --preset release
	cmake --build --preset release -j 2

run: build
	./build/sonodem validate

test: build
	ctest --preset release

# Builds the module and installs the package into /usr/bin/python3's site directory
# (/usr/local/lib/python3.X/dist-packages on Debian): no environment variable needed to import it.
python: deps
	cmake --preset release -DSONODEM_BUILD_PYTHON=ON
	cmake --build --preset release -j 2 --target _sonodem
	cmake --install build --component python
	cd / && /usr/bin/python3 -c "import sonodem; print('installed sonodem', sonodem.__version__, 'in', sonodem.__path__[0])"

python-uninstall:
	rm -rf "$$(/usr/bin/python3 -c "import sysconfig; print(sysconfig.get_path('platlib'))")/sonodem"

validate-streaming: build
	./build/tests/sonodem_streaming_validation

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

# The averaged scheme against the resolved one: Table 1 in both conventions (the test), then the
# 333-particle volume side by side (minutes).
validate-averaged: build
	./build/tests/sonodem_validation --gtest_filter='Table1.AveragedScheme*:Table1.HistoryPredictor*'
	./bench/averaged_vs_resolved.sh build/sonodem 0.2 paper 3 h1

# MPI build (docs/mpi.md): build-mpi/sonodem, run as mpirun -np 4 build-mpi/sonodem run CASE.toml.
# Its tests compare with the single-machine build/sonodem when that exists.
mpi:
	@./scripts/install-deps.sh --mpi
	cmake --preset mpi -DSERIAL_SONODEM=$(if $(wildcard build/sonodem),$(CURDIR)/build/sonodem,)
	cmake --build --preset mpi -j 2

test-mpi: mpi
	ctest --preset mpi

clean:
	rm -rf build build-asan build-mpi out
