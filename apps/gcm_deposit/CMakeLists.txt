add_executable(gcm-deposit main.cpp)
target_link_libraries(gcm-deposit PRIVATE gcm::solver gcm::io fmt::fmt)
gcm_set_warnings(gcm-deposit)
install(TARGETS gcm-deposit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
