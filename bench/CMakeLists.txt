# Benchmarks (Google Benchmark from Debian). Speed is measured here, never in tests.
find_package(benchmark REQUIRED)
add_executable(gcm_micro_bench micro_bench.cpp)
target_link_libraries(gcm_micro_bench PRIVATE gcm::solver gcm::analysis benchmark::benchmark OpenMP::OpenMP_CXX)
gcm_set_warnings(gcm_micro_bench)

# Replays one load step of a run (solver tuning on the steps that matter).
add_executable(gcm-step-replay step_replay.cpp)
target_link_libraries(gcm-step-replay PRIVATE gcm::cli gcm::solver gcm::io fmt::fmt OpenMP::OpenMP_CXX
                                              nlohmann_json::nlohmann_json)
gcm_set_warnings(gcm-step-replay)
target_include_directories(gcm-step-replay PRIVATE ${PROJECT_SOURCE_DIR}/apps)
