# The two entry points of the README: `make run` (main job) and `make test` (whole suite).
.PHONY: deps build run test bench validate-long clean mpi test-mpi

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

# MPI build (docs/mpi.md): build-mpi/sonodem, run as mpirun -np 4 build-mpi/sonodem run CASE.toml.
# Its tests compare with the single-machine build/sonodem when that exists.
mpi:
	@./scripts/install-deps.sh --mpi
	cmake --preset mpi -DSERIAL_SONODEM=$(if $(wildcard build/sonodem),$(CURDIR)/build/sonodem,)
	cmake --build --preset mpi -j 2

test-mpi: mpi
	ctest --preset mpi

clean:
	rm -rf build build-debug build-mpi out
