#!/usr/bin/env bash
# Regenerates the golden traces of tests/golden/ from tests/golden/manifest.txt, on purpose only:
# when a change of results is intended. Prints the aic-compare report of each old golden trace
# against its replacement, for the commit message (see docs/compare.md, "Golden traces").
#
# Usage: scripts/regenerate-golden.sh [--build-dir DIR] [--no-build] [NAME]...
#   --build-dir DIR  build folder holding (or to hold) aic-sim and aic-compare (default: build)
#   --no-build       use the binaries as they are instead of building them first
#   NAME...          regenerate only these manifest entries (default: all)
# The new files replace the old ones only when every requested run succeeded.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
golden="$root/tests/golden"
manifest="$golden/manifest.txt"
build="$root/build"
do_build=1
only=()

usage() { sed -n '2,10p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die() { echo "regenerate-golden: error: $*" >&2; exit 2; }

while (($# > 0)); do
  case "$1" in
    --build-dir)
      (($# >= 2)) || die "--build-dir needs a folder"
      build=$2
      shift 2
      ;;
    --no-build) do_build=0; shift ;;
    -h | --help) usage; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) only+=("$1"); shift ;;
  esac
done

build=$(realpath -m "$build")
[[ -f "$manifest" ]] || die "$manifest: no such file"

if ((do_build)); then
  if [[ ! -f "$build/CMakeCache.txt" ]]; then
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DAIC_BUILD_BENCHMARKS=OFF
  fi
  cmake --build "$build" --target aic-sim aic-compare -j2
fi

find_binary() {
  local name=$1 path="$build/apps/$1/$1"
  if [[ ! -x "$path" ]]; then
    path=$(find "$build" -type f -name "$name" -perm -u+x -print -quit 2>/dev/null || true)
  fi
  [[ -n "$path" && -x "$path" ]] || die "no $name under $build (build it, or drop --no-build)"
  echo "$path"
}
sim=$(find_binary aic-sim)
compare=$(find_binary aic-compare)

# Parse the manifest first, so that a bad line changes nothing.
names=() scenarios=() overrides=()
line_number=0
while IFS= read -r line || [[ -n "$line" ]]; do
  line_number=$((line_number + 1))
  [[ "$line" =~ ^[[:space:]]*(#|$) ]] && continue
  read -r -a fields <<<"$line"
  ((${#fields[@]} >= 2)) || die "$manifest:$line_number: expected NAME SCENARIO [KEY=VALUE]..."
  for kv in "${fields[@]:2}"; do
    [[ "$kv" == ?*=* ]] || die "$manifest:$line_number: override '$kv' is not KEY=VALUE"
  done
  [[ -f "$root/${fields[1]}" ]] || die "$manifest:$line_number: scenario ${fields[1]} not found"
  names+=("${fields[0]}")
  scenarios+=("${fields[1]}")
  overrides+=("${fields[*]:2}")
done <"$manifest"

for name in "${only[@]}"; do
  found=0
  for known in "${names[@]}"; do [[ "$known" == "$name" ]] && found=1; done
  ((found)) || die "'$name' is not in $manifest"
done

# New files are written beside the old ones (same file system) and moved in at the end.
work=$(mktemp -d "$golden/.regenerate.XXXXXX")
trap 'rm -rf "$work"' EXIT

made=()
for i in "${!names[@]}"; do
  name=${names[$i]}
  if ((${#only[@]} > 0)); then
    wanted=0
    for n in "${only[@]}"; do [[ "$n" == "$name" ]] && wanted=1; done
    ((wanted)) || continue
  fi
  args=()
  for kv in ${overrides[$i]}; do args+=(--set "$kv"); done
  echo "== $name: aic-sim ${scenarios[$i]} ${args[*]}"
  "$sim" "$root/${scenarios[$i]}" -o "$work/$name.h5" "${args[@]}" --quiet ||
    die "aic-sim failed for $name; the golden traces are unchanged"
  made+=("$name")
done

for name in "${made[@]}"; do
  echo
  if [[ -f "$golden/$name.h5" ]]; then
    echo "== $name: old golden (reference) vs new (candidate)"
    status=0
    # Relative names keep the report readable in a commit message.
    (cd "$root" && "$compare" "tests/golden/$name.h5" "tests/golden/${work##*/}/$name.h5" \
      --tolerances tests/golden/tolerances.yaml) || status=$?
    if ((status > 1)); then
      echo "regenerate-golden: warning: aic-compare could not compare the old $name.h5 (exit" \
        "$status, message above); review the new trace by other means" >&2
    fi
  else
    echo "== $name: new golden trace (there was none)"
  fi
done

for name in "${made[@]}"; do
  mv -f "$work/$name.h5" "$golden/$name.h5"
  echo "wrote tests/golden/$name.h5 ($(du -k "$golden/$name.h5" | cut -f1) KiB)"
done
