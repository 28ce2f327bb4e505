# The command-line programs: thin, they parse arguments, call the libraries, print.
# Every program lands in build/<preset>/apps/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_subdirectory(cli)
# gcm-simulate is a library and a one-line main: a test program registers a contact law of
# its own, then runs the same simulate_main (tests/apps/).
add_library(gcm_simulate_app STATIC
  gcm_simulate/bed.cpp
  gcm_simulate/progress.cpp
  gcm_simulate/simulate_main.cpp
  gcm_simulate/simulation.cpp)
target_link_libraries(gcm_simulate_app PUBLIC gcm::solver gcm::io
                                       PRIVATE gcm::cli fmt::fmt nlohmann_json::nlohmann_json
                                               OpenMP::OpenMP_CXX)
gcm_set_warnings(gcm_simulate_app)
target_include_directories(gcm_simulate_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(gcm-simulate gcm_simulate/main.cpp)
target_link_libraries(gcm-simulate PRIVATE gcm_simulate_app)
gcm_set_warnings(gcm-simulate)
install(TARGETS gcm-simulate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_subdirectory(gcm_deposit)
add_subdirectory(gcm_export)
add_subdirectory(gcm_analyze)
