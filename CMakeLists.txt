cmake_minimum_required(VERSION 3.25)
project(gcm VERSION 0.1.0 DESCRIPTION "Granular compaction mechanics" LANGUAGES C CXX)

if(PROJECT_SOURCE_DIR STREQUAL PROJECT_BINARY_DIR)
  message(FATAL_ERROR "In-source builds are not allowed: use a preset, e.g. cmake --preset dev")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GCM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(GCM_BUILD_TESTS "Build the test suite" ON)
option(GCM_BUILD_BENCHMARKS "Build the benchmarks (needs Google Benchmark)" OFF)
option(GCM_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(GcmHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(GSL REQUIRED)
find_package(NLopt REQUIRED)
find_package(nanoflann REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(CHOLMOD REQUIRED)

# Modules, in dependency order (docs/design.md §2).
add_subdirectory(core)
add_subdirectory(fitting)
add_subdirectory(solver)
add_subdirectory(io)
# Provenance recorded in every run.json. The commit is read at every build, not only at
# configure time, so that a rebuilt binary never reports the commit it was configured at.
set(gcm_git_commit_source ${PROJECT_BINARY_DIR}/generated/git_commit.cpp)
add_custom_target(gcm_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${gcm_git_commit_source}
          -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${gcm_git_commit_source}
  COMMENT "Reading the git commit for the provenance"
  VERBATIM)
target_sources(gcm_io PRIVATE ${gcm_git_commit_source})
add_dependencies(gcm_io gcm_git_commit)
target_compile_definitions(gcm_io PRIVATE GCM_VERSION="${PROJECT_VERSION}")
add_subdirectory(analysis)
add_subdirectory(apps)

if(GCM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GCM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

include(GcmInstall)
