add_executable(aic-sim main.cpp)
target_link_libraries(aic-sim PRIVATE aic::runner Boost::program_options aic_program aic_warnings aic_sanitizers)
