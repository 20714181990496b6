find_package(benchmark REQUIRED)

add_executable(sonodem_bench bench_wake.cpp bench_pair.cpp bench_volume.cpp bench_radiation.cpp)
# The bare kernel is compiled like the wake kernel (vector exp needs -ffast-math).
set_source_files_properties(bench_wake.cpp PROPERTIES COMPILE_OPTIONS "-ffast-math")
target_link_libraries(sonodem_bench PRIVATE sonodem_huge_pages sonodem_config sonodem_core benchmark::benchmark_main)
target_compile_definitions(sonodem_bench PRIVATE SONODEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The baseline of the `sonodem pairs` speed requirement: a minimal single-threaded two-particle
# loop over the same rows, with no configuration, no effects list and no output.
add_executable(minimal_pair_loop minimal_pair_loop.cpp)

add_executable(volume_scaling volume_scaling.cpp)
target_link_libraries(volume_scaling PRIVATE sonodem_huge_pages sonodem_config sonodem_core)
