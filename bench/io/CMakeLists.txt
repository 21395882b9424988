# Cost of logging: rows per second that the trace writer sustains (40 columns, as aic-sim logs).
add_executable(bench_io trace_writer_bench.cpp)
target_link_libraries(bench_io PRIVATE aic::io benchmark::benchmark_main aic_warnings
  aic_sanitizers)
