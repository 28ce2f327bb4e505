# Tests that run the real gcm-simulate executable (spawned, with timeouts): bad input,
# faults (kill and resume, lock, read-only and full file systems, unwritable frames),
# determinism, the VTK output (output.vtk) and the in-step progress (--heartbeat).
# The executable's path is compiled in, and it is built before the tests.
set(GCM_SIMULATE_TEST_LIBS gcm::io nlohmann_json::nlohmann_json fmt::fmt)

gcm_add_test(gcm_simulate_input_tests
  SOURCES bad_input_test.cpp
  LIBS ${GCM_SIMULATE_TEST_LIBS})

gcm_add_test(gcm_simulate_run_tests
  SOURCES fault_test.cpp determinism_test.cpp vtk_output_test.cpp progress_test.cpp
  LIBS ${GCM_SIMULATE_TEST_LIBS})

foreach(target gcm_simulate_input_tests gcm_simulate_run_tests)
  target_compile_definitions(${target} PRIVATE GCM_SIMULATE_EXE="$<TARGET_FILE:gcm-simulate>")
  add_dependencies(${target} gcm-simulate)
endforeach()

# A contact law from outside the library: its file pair (linear_spring_law.*) and the
# one line that registers it before gcm-simulate's simulate_main
# (simulate_with_test_law_main.cpp), run through gcm-simulate and the plain gcm-analyze.
add_executable(gcm-simulate-test-law simulate_with_test_law_main.cpp linear_spring_law.cpp)
target_link_libraries(gcm-simulate-test-law PRIVATE gcm_simulate_app)
gcm_set_warnings(gcm-simulate-test-law)
gcm_add_test(gcm_test_law_tests
  SOURCES test_law_test.cpp
  LIBS ${GCM_SIMULATE_TEST_LIBS})
target_compile_definitions(gcm_test_law_tests PRIVATE
  GCM_SIMULATE_EXE="$<TARGET_FILE:gcm-simulate-test-law>"
  GCM_ANALYZE_EXE="$<TARGET_FILE:gcm-analyze>")
add_dependencies(gcm_test_law_tests gcm-simulate-test-law gcm-analyze)

# The command-line reader the programs share (apps/cli/), on a table of its own.
gcm_add_test(gcm_cli_tests
  SOURCES command_line_test.cpp
  LIBS gcm::cli)
