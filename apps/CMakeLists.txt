# The command-line programs: thin, they parse arguments, call the libraries, print.
# Every program lands in build/<preset>/apps/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_executable(gcm-simulate
  gcm_simulate/main.cpp
  gcm_simulate/bed.cpp
  gcm_simulate/progress.cpp
  gcm_simulate/simulation.cpp)
target_link_libraries(gcm-simulate PRIVATE gcm::solver gcm::io fmt::fmt nlohmann_json::nlohmann_json
                                           OpenMP::OpenMP_CXX)
gcm_set_warnings(gcm-simulate)
target_include_directories(gcm-simulate PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
install(TARGETS gcm-simulate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_subdirectory(gcm_deposit)
add_subdirectory(gcm_export)
add_subdirectory(gcm_analyze)
