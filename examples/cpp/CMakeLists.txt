# The C++ examples of docs/cpp-api.md, built against an installed aic:
#   cmake -S PREFIX/share/aic/examples/cpp -B build -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build && build/scenario_in_memory && build/own_loop
cmake_minimum_required(VERSION 3.25)
project(aic_examples LANGUAGES CXX)
find_package(aic CONFIG REQUIRED)

# A scenario loaded, edited in C++ and run in memory; a bad edit refused, naming the field.
add_executable(scenario_in_memory scenario_in_memory.cpp)
target_link_libraries(scenario_in_memory PRIVATE aic::runner)
target_compile_definitions(scenario_in_memory PRIVATE AIC_SHARE_DIR="${aic_SHARE_DIR}")

# The sampled controller in a loop of one's own. It instantiates aic's physics templates, so it is
# compiled as the libraries were (aic::eigen_as_built): its loop then gives runner::run's numbers
# bit for bit.
add_executable(own_loop own_loop.cpp)
target_link_libraries(own_loop PRIVATE aic::runner aic::eigen_as_built)
target_compile_definitions(own_loop PRIVATE AIC_SHARE_DIR="${aic_SHARE_DIR}")
