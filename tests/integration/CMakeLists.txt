# End-to-end: gcm-simulate on the example packing, every frame checked independently.
gcm_add_test(gcm_integration_tests SOURCES frame_check_test.cpp LIBS gcm::io)
target_compile_definitions(gcm_integration_tests PRIVATE
                           GCM_SIMULATE="$<TARGET_FILE:gcm-simulate>")
add_dependencies(gcm_integration_tests gcm-simulate)
