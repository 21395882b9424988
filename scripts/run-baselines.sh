#!/usr/bin/env bash
# The adaptive controller of the paper against its baselines (configs/baselines/), for Test 1
# and Test 2: runs the six scenarios, writes OUT/baselines.md (the side-by-side table of the
# README) and draws the overlays with `aic-plot compare` into OUT/figures/.
#   scripts/run-baselines.sh [OUT]       (default OUT: out/baselines)
# aic-sim: $AIC_SIM, else build/apps/aic-sim/aic-sim of this checkout.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-out/baselines}"
sim="${AIC_SIM:-$root/build/apps/aic-sim/aic-sim}"
if [[ ! -x "$sim" ]]; then
  echo "run-baselines: no aic-sim at $sim: build it or set AIC_SIM" >&2
  exit 2
fi
mkdir -p "$out/figures"
: >"$out/baselines.md.tmp"
for test in test1_unconstrained test2_ring_contact; do
  short="${test%%_*}"
  "$sim" "$root/configs/paper/$test.yaml" -o "$out/${short}_adaptive.h5" -q
  "$sim" "$root/configs/baselines/${short}_nominal_fixed.yaml" -o "$out/${short}_nominal_fixed.h5" -q
  "$sim" "$root/configs/baselines/${short}_known_model.yaml" -o "$out/${short}_known_model.h5" -q
  {
    echo "$short"
    echo
    PYTHONPATH="$root/scripts" /usr/bin/python3 -m aic_tools.metrics \
      "adaptive (paper)=$out/${short}_adaptive.h5" \
      "nominal θ̂(0), no adaptation=$out/${short}_nominal_fixed.h5" \
      "known model, no adaptation=$out/${short}_known_model.h5"
    echo
  } >>"$out/baselines.md.tmp"
  "$root/scripts/aic-plot" compare "$out/${short}_adaptive.h5" "$out/${short}_nominal_fixed.h5" \
    "$out/${short}_known_model.h5" --label "adaptive (paper)" \
    --label "nominal θ̂(0), no adaptation" --label "known model, no adaptation" \
    -o "$out/figures" --prefix "${short}_baselines_" --dpi 80 >/dev/null
done
mv "$out/baselines.md.tmp" "$out/baselines.md"
cat "$out/baselines.md"
echo "figures: $out/figures"
