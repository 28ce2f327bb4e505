# End-to-end: gcm-simulate on the example packing, every frame checked independently.
gcm_add_test(gcm_integration_tests SOURCES frame_check_test.cpp LIBS gcm::io)
target_compile_definitions(gcm_integration_tests PRIVATE
                           GCM_SIMULATE="$<TARGET_FILE:gcm-simulate>")
add_dependencies(gcm_integration_tests gcm-simulate)

# gcm-simulate's deposited bed (frame 0 of a run) read back and checked with the test's own
# geometry: no overlaps, every sphere stable.
gcm_add_test(gcm_bed_file_tests SOURCES bed_file_test.cpp LIBS gcm::io)
target_compile_definitions(gcm_bed_file_tests PRIVATE GCM_SIMULATE="$<TARGET_FILE:gcm-simulate>")
add_dependencies(gcm_bed_file_tests gcm-simulate)

# Dumps written by LIGGGHTS (tests/io/fixtures/liggghts) imported by gcm-simulate and
# compacted a few steps.
gcm_add_test(gcm_liggghts_bed_tests SOURCES liggghts_bed_test.cpp LIBS gcm::io)
target_compile_definitions(gcm_liggghts_bed_tests PRIVATE
                           GCM_SIMULATE="$<TARGET_FILE:gcm-simulate>")
add_dependencies(gcm_liggghts_bed_tests gcm-simulate)
