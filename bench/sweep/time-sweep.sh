#!/bin/bash
# Whole-process timings of docs/sweeps.md ("Speed of a sweep"), from a build tree:
#   bench/sweep/time-sweep.sh OUT [JOBS]
# plans bench/sweep/kp_kd_40.yaml into OUT/sweep with aic-sweep (timing the whole sweep), then
# times aic-batch alone on the planned points against a serial shell loop of aic-sim on the same
# points, and aic-batch on 200 points of 0.01 s (with traces) and on 1000 and 10000 points of
# 0.01 s with output.content=summary (wall time and maximum resident size).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:?usage: time-sweep.sh OUT [JOBS]}
jobs=${2:-2}
sim=${AIC_SIM:-$root/build/apps/aic-sim/aic-sim}
batch=$(dirname "$sim")/../aic-batch/aic-batch
py=/usr/bin/python3
mkdir -p "$out"
out=$(cd "$out" && pwd)
rm -rf "$out/sweep"
/usr/bin/time -f "aic-sweep run (40 points, -j $jobs, planning included): %e s" \
  env AIC_SIM="$sim" "$root/scripts/aic-sweep" run "$here/kp_kd_40.yaml" -o "$out/sweep" -j "$jobs" -q
"$py" - "$out" "$sim" <<'PY'
import json, os, shlex, sys
out, sim = sys.argv[1], sys.argv[2]
plan = json.load(open(os.path.join(out, "sweep", "plan.json")))
with open(os.path.join(out, "points.tsv"), "w") as f, open(os.path.join(out, "loop.sh"), "w") as g:
    for r in plan["runs"]:
        sets = [f"{k}={v}" for k, v in r["set"]]
        f.write("\t".join([os.path.join(out, "engine", r["name"]), r["hash"], plan["base"]] + sets) + "\n")
        g.write(" ".join([shlex.quote(sim), shlex.quote(plan["base"])]
                         + [f"--set {shlex.quote(s)}" for s in sets]
                         + ["-o", shlex.quote(os.path.join(out, "loop", r["name"] + ".h5")), "-q"]) + "\n")
for name, n, extra in (("overhead", 200, []), ("summary1k", 1000, ["output.content=summary"]),
                       ("summary10k", 10000, ["output.content=summary"])):
    with open(os.path.join(out, name + ".tsv"), "w") as f:
        for i in range(n):
            f.write("\t".join([os.path.join(out, name, f"{i:05d}"), "-", plan["base"],
                               "simulation.duration=0.01",
                               f"controller.proportional_gain=[{10000 + i}, {10000 + i}]"] + extra) + "\n")
PY
mkdir -p "$out/loop"
/usr/bin/time -f "aic-batch alone (40 points, -j $jobs): %e s, %M kB" "$batch" "$out/points.tsv" -j "$jobs" >/dev/null
/usr/bin/time -f "serial loop of 40 aic-sim: %e s" bash "$out/loop.sh"
/usr/bin/time -f "aic-batch, 200 points of 0.01 s with traces (-j $jobs): %e s wall, %U s user, %S s sys" \
  "$batch" "$out/overhead.tsv" -j "$jobs" >/dev/null
/usr/bin/time -f "aic-batch, 1000 summary-only points of 0.01 s (-j $jobs): %e s wall, %U s user, %S s sys, %M kB" \
  "$batch" "$out/summary1k.tsv" -j "$jobs" >/dev/null
/usr/bin/time -f "aic-batch, 10000 summary-only points of 0.01 s (-j $jobs): %e s wall, %U s user, %S s sys, %M kB" \
  "$batch" "$out/summary10k.tsv" -j "$jobs" >/dev/null
uptime
