#!/usr/bin/env bash
# The run command: installs what is missing (Debian 12, as root), builds aic-sim and runs the
# paper's Test 1. The trace is written to out/test1_unconstrained.h5.
set -euo pipefail
cd "$(dirname "$0")/.."

AIC_WITH_SLURM=0 bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target aic-sim -j"$(nproc)"
mkdir -p out
build/apps/aic-sim/aic-sim configs/paper/test1_unconstrained.yaml -o out/test1_unconstrained.h5
echo "HDF5 trace: $(pwd)/out/test1_unconstrained.h5"
