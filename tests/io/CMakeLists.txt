# hdf5::hdf5 is linked only so that frame tests can inspect and tamper with files.
gcm_add_test(gcm_io_tests
  SOURCES
    config_io_test.cpp
    frame_io_test.cpp
    packing_io_test.cpp
    run_directory_test.cpp
    vtk_reconcile_test.cpp
    vtk_writer_test.cpp
  LIBS gcm::io hdf5::hdf5)
# GCC 12 reports a false maybe-uninitialized inside libstdc++'s <regex> (used by the VTK
# reader of vtk_writer_test.cpp) at -O1 and above; it is not in gcm's code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(gcm_io_tests PRIVATE -Wno-maybe-uninitialized)
endif()
