# gcm-analyze: thin, it parses arguments, opens the run directories (io) and hands their
# frames to the analysis library, which computes, fits and writes the report.
add_executable(gcm-analyze main.cpp progress.cpp run_source.cpp)
target_link_libraries(gcm-analyze PRIVATE gcm::cli gcm::analysis gcm::io fmt::fmt)
gcm_set_warnings(gcm-analyze)
target_include_directories(gcm-analyze PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
install(TARGETS gcm-analyze RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
