# A downstream project: find_package(gcm) from an installed tree and link gcm::solver.
cmake_minimum_required(VERSION 3.25)
project(gcm_consumer LANGUAGES C CXX)
find_package(gcm REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gcm::solver)
