find_package(GTest REQUIRED)
include(GoogleTest)

# gcm_add_test(NAME SOURCES ... LIBS ...): one GoogleTest executable, its tests
# registered with ctest one by one. Tests find shared data through GCM_SOURCE_DIR.
function(gcm_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE GCM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             GCM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gcm_set_warnings(${name})
  # ctest runs two tests at a time on two cores: OpenMP threads that spin at barriers
  # would wait for a descheduled partner (a fine-grain determinism test took minutes).
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 ENVIRONMENT OMP_WAIT_POLICY=passive)
endfunction()

add_subdirectory(core)
add_subdirectory(fitting)
add_subdirectory(solver)
add_subdirectory(io)
add_subdirectory(apps)
add_subdirectory(integration)
add_subdirectory(reference)

# find_package(gcm) from an installed tree (after the build: install needs every target).
add_test(NAME gcm_consumer.FindPackageAndLinkSolver
         COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(gcm_consumer.FindPackageAndLinkSolver PROPERTIES TIMEOUT 600)

if(GCM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
add_subdirectory(analysis)
add_subdirectory(python)
