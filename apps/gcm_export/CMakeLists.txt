add_executable(gcm-export-vtk main.cpp)
target_link_libraries(gcm-export-vtk PRIVATE gcm::cli gcm::io fmt::fmt)
gcm_set_warnings(gcm-export-vtk)
install(TARGETS gcm-export-vtk RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
