# A project of its own that uses an installed aic through its CMake package.
cmake_minimum_required(VERSION 3.25)
project(aic_consumer LANGUAGES CXX)
find_package(aic CONFIG REQUIRED)
# The installed data (configs/, python/) of whichever prefix the package was found in.
message(STATUS "aic_SHARE_DIR: ${aic_SHARE_DIR}")
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE aic::runner)
