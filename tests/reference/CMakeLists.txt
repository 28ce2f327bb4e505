# Reference tables (reports/reference/, README "Reference tables"): the four small runs
# are simulated again with this build's gcm-simulate (one ctest test each, one thread, so
# that ctest -j2 runs two at a time), analysed with its gcm-analyze, and every number of
# the fresh report is compared with the committed one by gcm_reference_compare.
#
# The runs take minutes in an optimised build and far longer in a Debug or sanitizer
# build, so the tests are registered by default only for Release builds without
# -fsanitize (the release preset, what CI's first stage runs); GCM_REFERENCE_TESTS
# overrides. The comparator is always built (scripts/reference.sh uses it) and always
# tested, on a small hand-written report (seconds).
add_executable(gcm_reference_compare compare_reports.cpp)
target_link_libraries(gcm_reference_compare PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
gcm_set_warnings(gcm_reference_compare)
add_test(NAME gcm_reference.compare
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_test.sh
                 $<TARGET_FILE:gcm_reference_compare>)
set_tests_properties(gcm_reference.compare PROPERTIES LABELS reference TIMEOUT 60)

# The committed reports/reference/COMPARISON.md (the report against the paper's tables,
# scripts/compare-paper.py) must be what the committed report.json gives, and the script
# must refuse malformed input. Python 3 only, seconds, no simulation: always registered;
# without a Python 3 interpreter they are registered disabled, so that ctest lists them as
# not run instead of leaving them out silently. The timeout guards against a hang: the
# malformed-input test runs the script 22 times, 20-36 s in earlier runs, and took more
# than 60 s in a release `ctest -j2` beside a sanitizer test run.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(gcm_python ${Python3_EXECUTABLE})
else()
  set(gcm_python python3)
  message(WARNING "Python 3 not found: the gcm_reference.comparison_* tests are disabled")
endif()
add_test(NAME gcm_reference.comparison_regenerates
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/reference.sh --check-comparison)
add_test(NAME gcm_reference.comparison_rejects_malformed
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/comparison_test.sh ${gcm_python}
                 ${PROJECT_SOURCE_DIR})
# scripts/reproduce-paper.sh --spheres: the scaled configs, and bad counts refused.
add_test(NAME gcm_reference.reproduce_scaled_configs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_test.sh ${gcm_python}
                 ${PROJECT_SOURCE_DIR})
# scripts/finite-size-table.py: sizes from run.json, sorted columns, bad input refused.
add_test(NAME gcm_reference.finite_size_table
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/finite_size_test.sh ${gcm_python}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(gcm_reference.comparison_regenerates
                     gcm_reference.comparison_rejects_malformed
                     gcm_reference.reproduce_scaled_configs
                     gcm_reference.finite_size_table PROPERTIES
                     ENVIRONMENT "PYTHON=${gcm_python}"
                     LABELS reference
                     TIMEOUT 300)
if(NOT Python3_Interpreter_FOUND)
  set_tests_properties(gcm_reference.comparison_regenerates
                       gcm_reference.comparison_rejects_malformed
                       gcm_reference.reproduce_scaled_configs
                       gcm_reference.finite_size_table PROPERTIES DISABLED TRUE)
endif()

set(gcm_reference_default OFF)
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  set(gcm_reference_default ON)
endif()
option(GCM_REFERENCE_TESTS "Register the reference-table check (minutes of simulation)"
       ${gcm_reference_default})

if(GCM_REFERENCE_TESTS)
  set(script ${PROJECT_SOURCE_DIR}/scripts/reference.sh)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
  set(programs
      GCM_SIMULATE=$<TARGET_FILE:gcm-simulate>
      GCM_ANALYZE=$<TARGET_FILE:gcm-analyze>
      GCM_REFERENCE_COMPARE=$<TARGET_FILE:gcm_reference_compare>
      PYTHON=${gcm_python})
  file(GLOB configs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/reports/reference/configs/*.json)
  foreach(config ${configs})
    get_filename_component(run ${config} NAME_WE)
    add_test(NAME gcm_reference.simulate.${run}
             COMMAND bash ${script} --simulate ${run} --work ${work} --threads 1)
    # COST: ctest starts the most expensive tests first, so the nonlocal runs (minutes,
    # the Hertz ones take seconds) overlap the rest of the suite.
    if(run MATCHES "^nonlocal")
      set(cost 3000)
    else()
      set(cost 100)
    endif()
    set_tests_properties(gcm_reference.simulate.${run} PROPERTIES
                         FIXTURES_SETUP gcm_reference_runs
                         ENVIRONMENT "${programs}"
                         LABELS reference
                         TIMEOUT 1800
                         COST ${cost})
  endforeach()
  add_test(NAME gcm_reference.check
           COMMAND bash ${script} --check --no-simulate --work ${work} --threads 2)
  set_tests_properties(gcm_reference.check PROPERTIES
                       FIXTURES_REQUIRED gcm_reference_runs
                       ENVIRONMENT "${programs}"
                       LABELS reference
                       TIMEOUT 900)
endif()
