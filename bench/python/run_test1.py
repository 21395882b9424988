#!/usr/bin/python3
"""aic.run of the paper's Test 1 (20 s, every step's row kept in memory), timed as
bench/runner/bench_run_in_memory times the C++ run: the wall time of each of REPEAT runs (at least 2),
then their mean, median and standard deviation, as the benchmark reports them. Run with the built package on the path:

    PYTHONPATH=build/python /usr/bin/python3 bench/python/run_test1.py [REPEAT]
"""

import os
import statistics
import sys
import time

import aic

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    repeat = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    scenario = aic.load(os.path.join(SOURCE, "configs", "paper", "test1_unconstrained.yaml"))
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        result = aic.run(scenario)
        times.append(time.perf_counter() - start)
        assert result.status == "completed", result.message
        del result
    print(f"aic.run Test 1: mean {1e3 * statistics.mean(times):.1f} ms, "
          f"median {1e3 * statistics.median(times):.1f} ms, "
          f"stddev {1e3 * statistics.stdev(times):.2f} ms over {repeat} runs")


if __name__ == "__main__":
    main()
