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
