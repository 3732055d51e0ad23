#!/usr/bin/env bash
# make fuzz: seeds each libFuzzer target and runs it for a bounded time, one at a time, then
# prints per target the executions, seconds, coverage (cov: edges, ft: features) and what it
# found. Exit 1 if any target found a crash, a leak, a timeout or an out-of-memory.
# Usage: run.sh FUZZ_BUILD_DIR KINE_BINARY [SECONDS] [TARGETS...]
#   corpora grow in FUZZ_BUILD_DIR/corpus/<target> across runs; findings land in
#   FUZZ_BUILD_DIR/findings/<target>/ (copy the ones worth keeping to tests/data/regress/).
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "$1" && pwd)
kine=$2
seconds=${3:-60}
shift 3 || shift $#
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(bvh gltf action_json character_json scene_json)

# Seeds: the repository's test data and files the program writes.
seeds=$build/seeds-$$  # per run, so two runs may go side by side
rm -rf "$seeds"
trap 'rm -rf "$seeds"' EXIT
mkdir -p "$seeds"/{bvh,gltf,action_json,character_json,scene_json} "$build/written"
written=$build/written
if [ ! -f "$written/demo/action.json" ]; then
  "$kine" demo --out "$written/demo" > /dev/null
  "$kine" learn --control ik --out "$written/ik" > /dev/null
fi
cp "$written/demo/action.json" "$seeds/action_json/fk.json"
cp "$written/ik/action.json" "$seeds/action_json/ik.json"
cp "$written/demo/door.bvh" "$seeds/bvh/door.bvh"
cp "$written/demo/door.glb" "$seeds/gltf/door.glb"
# Smaller variants: fewer frames make each execution faster.
"$kine" export "$written/demo/action.json" --format bvh --fps 2 --names cs -o "$seeds/bvh/door-cs.bvh" > /dev/null
"$kine" export "$written/demo/action.json" --format glb --fps 2 -o "$seeds/gltf/door-2fps.glb" > /dev/null
"$kine" export "$written/demo/action.json" --format gltf --fps 2 -o "$written/door-2fps.gltf" > /dev/null
"$build/kine_fuzz_embed_buffers" "$written/door-2fps.gltf" "$seeds/gltf/door-2fps.gltf"
cp "$here"/tests/data/*.bvh "$seeds/bvh/"
cp "$here"/tests/data/*.glb "$seeds/gltf/"
cp "$here"/tools/fuzz/seeds/character_json/* "$seeds/character_json/"
cp "$here"/tools/fuzz/seeds/scene_json/* "$seeds/scene_json/"
# The shipped scene files and the tests' (kine-scene version 1, obstacles as boxes and meshes).
cp "$here"/scenes/*.json "$here"/tests/data/scenes/*.json "$seeds/scene_json/"
# The fuzz findings kept as regression inputs seed the next runs (they are all read or
# refused now; one that crashed again would stop libFuzzer while it loads its seeds, which
# regress_tests in make test would already have said).
for t in bvh gltf action_json character_json scene_json; do
  [ -d "$here/tests/data/regress/$t" ] && cp "$here/tests/data/regress/$t"/* "$seeds/$t/"
done

# Reports go to the log; every finding aborts so libFuzzer keeps the input.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:abort_on_error=1:print_stacktrace=1}

summary=()
found_any=0
for t in "${targets[@]}"; do
  corpus=$build/corpus/$t
  findings=$build/findings/$t
  log=$build/logs/$t.log
  mkdir -p "$corpus" "$findings" "$(dirname "$log")"
  extra=()
  [ "$t" = bvh ] && extra+=(-dict="$here/tools/fuzz/bvh.dict")
  echo "fuzz: $t for ${seconds}s (log: $log)"
  start=$(date +%s)
  set +e
  nice -n 19 "$build/fuzz_$t" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb=2048 -artifact_prefix="$findings/" "${extra[@]}" "$corpus" "$seeds/$t" > "$log" 2>&1
  status=$?
  set -e
  elapsed=$(( $(date +%s) - start ))
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | tail -1 | awk '{print $2}')
  [ -n "$execs" ] || execs=$(grep -o '^#[0-9]*' "$log" | tail -1 | tr -d '#')
  cov=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$log" | tail -1)
  finding=$(grep -m1 -E '^SUMMARY: |^==[0-9]+== ?ERROR: libFuzzer|^fuzz: a reader let' "$log" | cut -c1-160 || true)
  artifact=$(grep -o "Test unit written to [^ ]*" "$log" | tail -1 | sed 's/Test unit written to //' || true)
  line="$t: ${execs:-0} executions, ${elapsed}s, ${cov:-no coverage line}"
  if [ $status -ne 0 ]; then
    found_any=1
    line="$line; FOUND: ${finding:-exit $status} -> ${artifact:-see $log}"
  else
    line="$line; nothing found"
  fi
  echo "  $line"
  summary+=("$line")
done

echo "fuzz summary (${seconds}s per target):"
printf '  %s\n' "${summary[@]}"
exit $found_any
