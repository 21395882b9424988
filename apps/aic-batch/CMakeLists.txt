add_executable(aic-batch main.cpp)
target_link_libraries(aic-batch PRIVATE aic::runner Boost::program_options aic_program aic_warnings aic_sanitizers)
