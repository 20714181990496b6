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

# The Python package (python/): pybind11 from Debian, for Debian's /usr/bin/python3 (not whatever
# python3 comes first on PATH). On by default when both are found.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(pybind11_FOUND AND Python3_Development.Module_FOUND)
  set(_sonodem_python_default ON)
else()
  set(_sonodem_python_default OFF)
endif()
option(SONODEM_BUILD_PYTHON "Build the sonodem Python package (pybind11)" ${_sonodem_python_default})

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)  # CRC-32 of checkpoints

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
  src/physics/streaming_wake.cpp
  src/physics/streaming_wake_kernel.cpp
  src/physics/streaming_row_avx512.cpp
  src/core/particles.cpp
  src/core/neighbours.cpp
  src/core/verlet_list.cpp
  src/core/near_search.cpp
  src/core/verlet_repair.cpp
  src/core/contact.cpp
  src/core/integrator.cpp
  src/core/averaged_integrator.cpp
  src/core/close_pairs.cpp
  src/core/averaged_close_pairs.cpp
  src/core/averaged_share.cpp
  src/core/averaged_contacts.cpp
  src/core/effect_spans.cpp
  src/core/averaged_near.cpp
  src/core/averaged_spans.cpp
  src/core/path_history.cpp
  src/physics/periodic_state.cpp
  src/core/simulation.cpp
  src/io/csv.cpp
  src/io/case_def.cpp
  src/io/case_limits.cpp
  src/io/case_unused.cpp
  src/io/volume_outputs.cpp
  src/io/checkpoint.cpp
  src/io/run_info.cpp
  src/cases/setup.cpp
  src/cases/pair.cpp
  src/cases/pair_sweep.cpp
  src/cases/volume.cpp
  src/cases/volume_run.cpp
  src/cases/validation.cpp
  src/io/progress.cpp
  src/cases/stats.cpp
  src/streaming/legendre.cpp
  src/streaming/sphere_flow.cpp
  src/streaming/unsteady_stokes.cpp
  src/streaming/mean_field.cpp
  src/streaming/periodic_streaming.cpp
  src/streaming/streaming_table.cpp
  src/cases/ensemble.cpp
  src/parallel/comm.cpp
  src/parallel/domain.cpp
  src/parallel/rank_checkpoint.cpp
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
set_source_files_properties(src/physics/wake.cpp src/physics/radiation_viscous_kernel.cpp src/physics/streaming_wake_kernel.cpp
  src/physics/streaming_row_avx512.cpp PROPERTIES COMPILE_OPTIONS "-ffast-math")
target_link_libraries(sonodem_core PUBLIC fmt::fmt OpenMP::OpenMP_CXX Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB)
# Eigen serves the streaming solver's small products, where threads only cost; the streaming
# wake loads its table from data/ in the source tree.
target_compile_definitions(sonodem_core PUBLIC SONODEM_VERSION="${PROJECT_VERSION}" EIGEN_DONT_PARALLELIZE
  PRIVATE SONODEM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_library(sonodem_config src/io/config.cpp)
target_link_libraries(sonodem_config PUBLIC sonodem_core PRIVATE tomlplusplus::tomlplusplus)

# Linked into each program (not into the Python module): the replaced operator new of
# src/core/huge_pages.cpp.
add_library(sonodem_huge_pages OBJECT src/core/huge_pages.cpp)

add_executable(sonodem
  apps/main.cpp
  apps/commands.cpp
  apps/validate.cpp
  apps/streaming.cpp
  apps/ensemble.cpp
)
target_link_libraries(sonodem PRIVATE sonodem_huge_pages sonodem_config sonodem_core CLI11::CLI11)
target_include_directories(sonodem PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(sonodem PRIVATE SONODEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(sonodem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(SONODEM_BUILD_PYTHON)
  # The extension module links the static libraries: they must be position independent. Without
  # semantic interposition GCC still inlines and clones across functions as in the non-PIC build.
  set_target_properties(sonodem_core sonodem_config PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(sonodem_core PRIVATE -fno-semantic-interposition)
  target_compile_options(sonodem_config PRIVATE -fno-semantic-interposition)
  add_subdirectory(python)
endif()
if(SONODEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SONODEM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
