cmake_minimum_required(VERSION 3.25)
project(sonodem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SONODEM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SONODEM_BUILD_BENCH "Build the Google Benchmark programs" ON)

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)

# MPI (Debian's OpenMPI): `make mpi` builds build-mpi/sonodem with it; off in the default build.
option(SONODEM_MPI "Build with MPI: volume runs and ensembles across ranks (docs/mpi.md)" OFF)
if(SONODEM_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

option(SONODEM_NATIVE "Compile for this machine's vector units (-march=native)" ON)
add_compile_options(-Wall -Wextra -Wpedantic -fno-math-errno)
if(SONODEM_NATIVE)
  add_compile_options(-march=native)
endif()

# The physics library: everything except the toml++ parser, which compiles slowly and lives
# alone in sonodem_config so that editing physics does not recompile it.
add_library(sonodem_core
  src/physics/acoustic_field.cpp
  src/physics/radiation_pressure.cpp
  src/physics/radiation_viscous_kernel.cpp
  src/physics/wake.cpp
  src/core/particles.cpp
  src/core/neighbours.cpp
  src/core/verlet_list.cpp
  src/core/contact.cpp
  src/core/integrator.cpp
  src/core/simulation.cpp
  src/io/csv.cpp
  src/io/case_def.cpp
  src/io/volume_outputs.cpp
  src/io/checkpoint.cpp
  src/io/run_info.cpp
  src/cases/setup.cpp
  src/cases/pair.cpp
  src/cases/pair_sweep.cpp
  src/cases/volume.cpp
  src/cases/volume_run.cpp
  src/io/progress.cpp
  src/cases/stats.cpp
  src/cases/validation.cpp
  src/cases/ensemble.cpp
  src/parallel/domain.cpp
  src/parallel/rank_share.cpp
)
if(SONODEM_MPI)
  target_sources(sonodem_core PRIVATE src/parallel/mpi_comm.cpp)
  target_link_libraries(sonodem_core PUBLIC MPI::MPI_CXX)
  target_compile_definitions(sonodem_core PUBLIC SONODEM_MPI=1)
endif()
target_include_directories(sonodem_core PUBLIC src)
# The wake kernel needs glibc's vector exp (libmvec), which GCC only calls under -ffast-math.
# The file avoids infinities and NaNs on purpose; reductions run in a fixed order per particle.
set_source_files_properties(src/physics/wake.cpp src/physics/radiation_viscous_kernel.cpp PROPERTIES COMPILE_OPTIONS "-ffast-math")
target_link_libraries(sonodem_core PUBLIC fmt::fmt OpenMP::OpenMP_CXX PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(sonodem_core PUBLIC SONODEM_VERSION="${PROJECT_VERSION}")

add_library(sonodem_config src/io/config.cpp)
target_link_libraries(sonodem_config PUBLIC sonodem_core PRIVATE tomlplusplus::tomlplusplus)

add_executable(sonodem
  apps/main.cpp
  apps/commands.cpp
  apps/validate.cpp
  apps/ensemble.cpp
)
target_link_libraries(sonodem PRIVATE sonodem_config sonodem_core CLI11::CLI11)
target_include_directories(sonodem PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(sonodem PRIVATE SONODEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(sonodem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(SONODEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SONODEM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
