# libFuzzer targets for the readers of untrusted files (docs/design.md §3): the config
# parser, the packing importers and the frame reader. Built with clang only
# (GCM_BUILD_FUZZERS=ON, added from tests/CMakeLists.txt); run by scripts/fuzz.sh.
#
# The targets link instrumented copies of gcm_core and gcm_io (same sources, include
# directories and definitions, compiled with -fsanitize=fuzzer-no-link,address,undefined)
# so that libFuzzer gets coverage from inside the parsers and the sanitizers check them,
# while gcm::io, the apps and the tests of this build tree stay as they are.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GCM_BUILD_FUZZERS needs clang (libFuzzer): configure a separate build "
                      "directory with CC=clang CXX=clang++")
endif()

set(GCM_SANITIZERS address,undefined)
set(GCM_FUZZ_COMMON_FLAGS -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)

# gcm_fuzz_copy(TARGET COPY): a static library COPY built from TARGET's sources with
# TARGET's include directories, definitions and dependencies; gcm::core dependencies are
# replaced by the instrumented gcm_core_fuzz.
function(gcm_fuzz_copy target copy)
  get_target_property(sources ${target} SOURCES)
  get_target_property(source_dir ${target} SOURCE_DIR)
  set(absolute_sources)
  foreach(source IN LISTS sources)
    cmake_path(ABSOLUTE_PATH source BASE_DIRECTORY "${source_dir}")
    list(APPEND absolute_sources "${source}")
  endforeach()
  add_library(${copy} STATIC ${absolute_sources})
  foreach(property INCLUDE_DIRECTORIES COMPILE_DEFINITIONS INTERFACE_INCLUDE_DIRECTORIES
                   INTERFACE_COMPILE_DEFINITIONS)
    get_target_property(value ${target} ${property})
    if(value)
      set_property(TARGET ${copy} PROPERTY ${property} "${value}")
    endif()
  endforeach()
  # Targets that generate some of the sources (the provenance's git commit) come along.
  get_target_property(generators ${target} MANUALLY_ADDED_DEPENDENCIES)
  if(generators)
    add_dependencies(${copy} ${generators})
  endif()
  get_target_property(libraries ${target} LINK_LIBRARIES)
  if(libraries)
    list(TRANSFORM libraries REPLACE "^gcm::core$" gcm_core_fuzz)
    target_link_libraries(${copy} PUBLIC ${libraries})
  endif()
  target_compile_features(${copy} PUBLIC cxx_std_20)
  target_compile_options(${copy} PRIVATE -fsanitize=fuzzer-no-link,${GCM_SANITIZERS}
                                         ${GCM_FUZZ_COMMON_FLAGS})
endfunction()

gcm_fuzz_copy(gcm_core gcm_core_fuzz)
gcm_fuzz_copy(gcm_io gcm_io_fuzz)

# gcm_add_fuzzer(NAME SOURCE): the executable gcm_fuzz_NAME; its seed corpus is
# tests/fuzz/corpus/NAME.
function(gcm_add_fuzzer name source)
  add_executable(gcm_fuzz_${name} ${source})
  target_link_libraries(gcm_fuzz_${name} PRIVATE gcm_io_fuzz gcm_core_fuzz)
  target_compile_options(gcm_fuzz_${name} PRIVATE -fsanitize=fuzzer,${GCM_SANITIZERS}
                                                  ${GCM_FUZZ_COMMON_FLAGS})
  target_link_options(gcm_fuzz_${name} PRIVATE -fsanitize=fuzzer,${GCM_SANITIZERS})
  gcm_set_warnings(gcm_fuzz_${name})
  # A short smoke run under ctest: every seed once (no mutation), which catches a target
  # that crashes on its own corpus. scripts/fuzz.sh does the real fuzzing.
  add_test(NAME gcm_fuzz_${name}.Seeds
           COMMAND gcm_fuzz_${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(gcm_fuzz_${name}.Seeds PROPERTIES TIMEOUT 120 LABELS fuzz ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endfunction()

gcm_add_fuzzer(config fuzz_config.cpp)
gcm_add_fuzzer(packing fuzz_packing.cpp)
gcm_add_fuzzer(frame fuzz_frame.cpp)
gcm_add_fuzzer(frame_bytes fuzz_frame_bytes.cpp)
