# MPI build only (issue 11): rank independence, checkpoints across rank counts, signals, ensembles.
if(SONODEM_MPI)
  # The single-machine suite runs in the default build; this build adds only what needs mpirun.
  set(FLYASH ${PROJECT_SOURCE_DIR}/examples/flyash/145dB_333_a720.toml)
  set(SERIAL_SONODEM "" CACHE FILEPATH "A single-machine sonodem to compare the MPI runs with (optional)")
  add_test(NAME mpi.rank_independence
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/rank_independence.sh $<TARGET_FILE:sonodem> ${FLYASH}
            ${CMAKE_CURRENT_BINARY_DIR}/mpi_ranks ${SERIAL_SONODEM})
  set_tests_properties(mpi.rank_independence PROPERTIES PASS_REGULAR_EXPRESSION "[0-9] passed, 0 failed" TIMEOUT 900)
  add_test(NAME mpi.ensemble
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/ensemble.sh $<TARGET_FILE:sonodem> ${FLYASH} ${CMAKE_CURRENT_BINARY_DIR}/mpi_ensemble)
  set_tests_properties(mpi.ensemble PROPERTIES PASS_REGULAR_EXPRESSION "1 passed, 0 failed" TIMEOUT 600)
  return()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(sonodem_unit
  unit/test_acoustic_field.cpp
  unit/test_lone_particle.cpp
  unit/test_wake.cpp
  unit/test_radiation_pressure.cpp
  unit/test_contact.cpp
  unit/test_integrators.cpp
  unit/test_config.cpp
  unit/test_input_limits.cpp
  unit/test_stats.cpp
  unit/test_volume.cpp
  unit/test_neighbours.cpp
  unit/test_near_search.cpp
  unit/test_verlet_repair.cpp
  unit/test_fast_expm1.cpp
  unit/test_streaming.cpp
  unit/test_streaming_wake.cpp
  unit/test_averaged.cpp
  unit/test_effect_spans.cpp
  unit/test_close_pairs.cpp
  unit/test_parallel.cpp
  unit/test_huge_pages.cpp
)
target_link_libraries(sonodem_unit PRIVATE sonodem_huge_pages sonodem_config sonodem_core GTest::gtest_main)
target_include_directories(sonodem_unit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sonodem_unit PRIVATE SONODEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# ctest runs two tests at a time on two cores: one OpenMP thread each (the thread-count test sets
# its own), so that spinning threads of one test do not stall the other.
set(ONE_THREAD ENVIRONMENT OMP_NUM_THREADS=1)
gtest_discover_tests(sonodem_unit DISCOVERY_TIMEOUT 60 PROPERTIES ${ONE_THREAD} LABELS unit)

add_executable(sonodem_validation
  validation/test_table1.cpp
  validation/test_flyash.cpp
  validation/test_table1_streaming.cpp
)
target_link_libraries(sonodem_validation PRIVATE sonodem_config sonodem_core GTest::gtest_main)
target_compile_definitions(sonodem_validation PRIVATE SONODEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(sonodem_validation DISCOVERY_TIMEOUT 60 PROPERTIES ${ONE_THREAD})

# The streaming solver at full resolution (about a minute): `make validate-streaming`, not in ctest.
add_executable(sonodem_streaming_validation validation/test_streaming_full.cpp)
target_link_libraries(sonodem_streaming_validation PRIVATE sonodem_core GTest::gtest_main)
target_include_directories(sonodem_streaming_validation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sonodem_streaming_validation PRIVATE SONODEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The program itself: bad input exits non-zero with a message that names the key.
set(EX ${PROJECT_SOURCE_DIR}/examples/gonzalez2003/pairs.toml)
add_test(NAME cli.unknown_key COMMAND sonodem run ${EX} --set acoustic.freq=700)
set_tests_properties(cli.unknown_key PROPERTIES WILL_FAIL FALSE PASS_REGULAR_EXPRESSION "unknown key 'acoustic.freq'.*did you mean 'acoustic.frequency'")
# A valid key the case does not use: a warning that names it and why, and the run goes on.
add_test(NAME cli.unused_key_warns COMMAND sonodem run ${EX} --set volume.count=500 --set integrator.phase_points=8
         -o ${CMAKE_CURRENT_BINARY_DIR}/cli_unused_key)
set_tests_properties(cli.unused_key_warns PROPERTIES PASS_REGULAR_EXPRESSION
  "warning: integrator.phase_points = 8 has no effect: it applies to integrator.scheme = \"averaged\".*warning: volume.count = 500 has no effect: it applies to volume cases.*agglomeration time: 14\\.6")
# The end-of-run table says how many particles the averaged scheme's last step treated as close
# pairs and evaluated (spans): late in a run these set the cost (docs/performance.md).
add_test(NAME cli.averaged_end_summary COMMAND sonodem run ${PROJECT_SOURCE_DIR}/examples/flyash/145dB_333_a720.toml
         --set run.t_end=0.01 --set output.vtk_interval=0 --set integrator.scheme=averaged
         --set integrator.span_max_periods=16 -o ${CMAKE_CURRENT_BINARY_DIR}/cli_averaged_end_summary)
set_tests_properties(cli.averaged_end_summary PROPERTIES PASS_REGULAR_EXPRESSION
  "averaged integrator, last step: [0-9]+ close-pair members \\([0-9.]+ % of the particles, evaluated at 3 sub-points per phase interval\\); [0-9.]+ % evaluated, [0-9.]+ % integrated")
add_test(NAME cli.missing_file COMMAND sonodem run ${PROJECT_SOURCE_DIR}/no/such/case.toml)
set_tests_properties(cli.missing_file PROPERTIES PASS_REGULAR_EXPRESSION "cannot open case file")
add_test(NAME cli.version COMMAND sonodem --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "sonodem ${PROJECT_VERSION}")
add_test(NAME cli.exit_status
  COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:sonodem> -DCASE=${EX} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_exit_status.cmake)
add_test(NAME cli.pair_run COMMAND sonodem run ${EX} -o ${CMAKE_CURRENT_BINARY_DIR}/cli_pair_run)
set_tests_properties(cli.pair_run PROPERTIES PASS_REGULAR_EXPRESSION "agglomeration time: 14\\.6[0-9]+ ms")
add_test(NAME cli.pair_run_radiation_pressure COMMAND sonodem run ${EX} --set radiation_pressure.enabled=true -o ${CMAKE_CURRENT_BINARY_DIR}/cli_pair_mpre)
set_tests_properties(cli.pair_run_radiation_pressure PROPERTIES PASS_REGULAR_EXPRESSION "agglomeration time: 66\\.[0-9]+ ms")
add_test(NAME cli.pairs_radiation_pressure_against_spec
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/pairs_against_spec.py $<TARGET_FILE:sonodem> ${EX}
          ${PROJECT_SOURCE_DIR}/examples/gonzalez2003/table1.csv ${CMAKE_CURRENT_BINARY_DIR}/pairs_mpre.csv t_spec_mpre_ms 0.05
          --set radiation_pressure.enabled=true)
set_tests_properties(cli.pairs_radiation_pressure_against_spec PROPERTIES PASS_REGULAR_EXPRESSION "20 rows within 5% of t_spec_mpre_ms")
# The main job: all three experiments, the paper's finding in the summary, the MPRE column and plot.
add_test(NAME cli.validate COMMAND sonodem validate -o ${CMAKE_CURRENT_BINARY_DIR}/cli_validate)
set_tests_properties(cli.validate PROPERTIES PASS_REGULAR_EXPRESSION
  "Orth\\+AWK\\+MPRE \\(viscous\\) +20 +-[0-9.]+%.*mpre vs t_spec_mpre_ms +20 .*The paper's finding.*sonodem +times with MPRE / without.*deviation_mpre.png")
add_test(NAME cli.set_string_without_quotes COMMAND sonodem run ${EX} --set wake.tangential=oseen --set run.t_end=0.02 -o ${CMAKE_CURRENT_BINARY_DIR}/cli_oseen)
set_tests_properties(cli.set_string_without_quotes PROPERTIES PASS_REGULAR_EXPRESSION "agglomeration time: 14\\.6[0-9]+ ms")
add_test(NAME cli.pairs_batch
  COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:sonodem> -DCASE=${EX} -DTABLE=${PROJECT_SOURCE_DIR}/examples/gonzalez2003/table1.csv
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/pairs_out.csv -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_pairs.cmake)

# No shell: output paths with quotes, spaces, $ and non-ASCII characters; plot failures reported.
add_test(NAME cli.no_shell
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/cli_no_shell.sh $<TARGET_FILE:sonodem> ${CMAKE_CURRENT_BINARY_DIR}/cli_no_shell)
set_tests_properties(cli.no_shell PROPERTIES PASS_REGULAR_EXPRESSION "2 passed, 0 failed" TIMEOUT 120)

# Fuzzing through the real program (tests/fuzz/fuzz_cli.py): 2000 mutated cases, tables, --set
# values and command lines from a fixed seed; `make fuzz-long` runs more.
add_test(NAME cli.fuzz COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_cli.py $<TARGET_FILE:sonodem>
         --iterations 2000 --seed 7 --jobs 2)
set_tests_properties(cli.fuzz PROPERTIES PASS_REGULAR_EXPRESSION "2000 inputs, 0 failures" TIMEOUT 900)

# Volume runs through the program: signals, kill -9, resume; VTK read back by VTK; plots.
set(FLYASH ${PROJECT_SOURCE_DIR}/examples/flyash/145dB_333_a720.toml)
add_test(NAME cli.volume_signals_and_resume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/cli_volume.sh $<TARGET_FILE:sonodem> ${FLYASH} ${CMAKE_CURRENT_BINARY_DIR}/cli_volume)
set_tests_properties(cli.volume_signals_and_resume PROPERTIES PASS_REGULAR_EXPRESSION "3 passed, 0 failed" TIMEOUT 300)
add_test(NAME cli.sigkill_five_times
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/cli_sigkill.sh $<TARGET_FILE:sonodem> ${FLYASH} ${CMAKE_CURRENT_BINARY_DIR}/cli_sigkill)
set_tests_properties(cli.sigkill_five_times PROPERTIES PASS_REGULAR_EXPRESSION "1 passed, 0 failed" TIMEOUT 400)
add_test(NAME cli.checkpoint_damage
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/cli_checkpoint.sh $<TARGET_FILE:sonodem> ${FLYASH} ${CMAKE_CURRENT_BINARY_DIR}/cli_checkpoint)
set_tests_properties(cli.checkpoint_damage PROPERTIES PASS_REGULAR_EXPRESSION "14 passed, 0 failed" TIMEOUT 300)
add_test(NAME cli.volume_outputs_run
  COMMAND sonodem run ${FLYASH} -q -o ${CMAKE_CURRENT_BINARY_DIR}/vtk_run --set run.t_end=0.004 --set output.vtk_interval=0.001
          --set output.interval=0.001 --set volume.count=300)
set_tests_properties(cli.volume_outputs_run PROPERTIES FIXTURES_SETUP vtk_run PASS_REGULAR_EXPRESSION "N/N0 = ")
add_test(NAME cli.vtk_read_back COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_vtk.py ${CMAKE_CURRENT_BINARY_DIR}/vtk_run)
set_tests_properties(cli.vtk_read_back PROPERTIES FIXTURES_REQUIRED vtk_run PASS_REGULAR_EXPRESSION "read back with vtkXMLPolyDataReader")
add_test(NAME cli.plot COMMAND sonodem plot ${CMAKE_CURRENT_BINARY_DIR}/vtk_run)
set_tests_properties(cli.plot PROPERTIES FIXTURES_REQUIRED vtk_run PASS_REGULAR_EXPRESSION "orientation: .*orientation.png\nplots: .*n_over_n0.png")
add_test(NAME cli.run_json
  COMMAND /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['version'] and d['conventions']['wake.tangential']=='paper' and d['config']['volume.count']==300 and d['status']=='complete'; print('run.json ok')" ${CMAKE_CURRENT_BINARY_DIR}/vtk_run/run.json)
set_tests_properties(cli.run_json PROPERTIES FIXTURES_REQUIRED vtk_run PASS_REGULAR_EXPRESSION "run.json ok")
add_test(NAME cli.volume_output_formats COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_outputs.py ${CMAKE_CURRENT_BINARY_DIR}/vtk_run)
set_tests_properties(cli.volume_output_formats PROPERTIES FIXTURES_REQUIRED vtk_run PASS_REGULAR_EXPRESSION "outputs ok")

# The Python package, imported from the build tree (python/sonodem there), one ctest entry per file
# so that ctest runs them side by side; they compare with the program itself (SONODEM_CLI).
if(SONODEM_BUILD_PYTHON)
  foreach(area case pairs volume validate examples)
    add_test(NAME python.${area}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${area}.py)
    set_tests_properties(python.${area} PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION " passed"
      FAIL_REGULAR_EXPRESSION "[0-9]+ (failed|error)"
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SONODEM_CLI=$<TARGET_FILE:sonodem>;MPLBACKEND=Agg")
  endforeach()
endif()

# One OpenMP thread for every test registered above (see ONE_THREAD).
get_property(all_tests DIRECTORY PROPERTY TESTS)
foreach(t ${all_tests})
  set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT OMP_NUM_THREADS=1)
endforeach()

# The streaming wake (docs/streaming.md): the mean field at points around particle 1.
add_test(NAME cli.streaming_points
  COMMAND sonodem streaming --config ${PROJECT_SOURCE_DIR}/examples/gonzalez2003/pairs_streaming.toml
          --points ${PROJECT_SOURCE_DIR}/tests/data/streaming_points.csv --output ${CMAKE_CURRENT_BINARY_DIR}/streaming_points.csv
          --set acoustic.frequency=1000)
set_tests_properties(cli.streaming_points PROPERTIES PASS_REGULAR_EXPRESSION "W = 0.4164 m/s, delta = 69.55 um")
add_test(NAME cli.streaming_pair_run COMMAND sonodem run ${PROJECT_SOURCE_DIR}/examples/gonzalez2003/pairs_streaming.toml
         -o ${CMAKE_CURRENT_BINARY_DIR}/cli_streaming_run)
set_tests_properties(cli.streaming_pair_run PROPERTIES PASS_REGULAR_EXPRESSION "agglomeration time: ")
