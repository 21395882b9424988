# aic-compare: thin command line over aic::compare.
add_executable(aic-compare main.cpp)
target_link_libraries(aic-compare PRIVATE aic::compare aic::io Boost::program_options aic_program
  aic_warnings aic_sanitizers)
target_compile_definitions(aic-compare PRIVATE AIC_VERSION="${PROJECT_VERSION}")
