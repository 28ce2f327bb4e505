# Unit tests of the analysis library (hand-made frames, synthetic series and runs).
gcm_add_test(gcm_analysis_tests
  SOURCES
    bond_order_test.cpp
    coordination_test.cpp
    distribution_fit_test.cpp
    ensemble_test.cpp
    held_uncertainty_test.cpp
    laws_test.cpp
    plots_test.cpp
    pressure_network_test.cpp
    report_test.cpp
    run_analysis_test.cpp
  LIBS gcm::analysis nlohmann_json::nlohmann_json fmt::fmt)

# gcm-analyze end to end: run directories written with io, the real executable run on them.
gcm_add_test(gcm_analyze_app_tests
  SOURCES analyze_app_test.cpp
  LIBS gcm::io nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(gcm_analyze_app_tests PRIVATE GCM_ANALYZE_EXE="$<TARGET_FILE:gcm-analyze>")
add_dependencies(gcm_analyze_app_tests gcm-analyze)

# A synthetic run at the reference size, for timing gcm-analyze (not a test):
#   gcm_analysis_synthetic_run OUT_DIR [particles] [frames] [law]
add_executable(gcm_analysis_synthetic_run synthetic_run_main.cpp)
target_link_libraries(gcm_analysis_synthetic_run PRIVATE gcm::io fmt::fmt)
gcm_set_warnings(gcm_analysis_synthetic_run)
