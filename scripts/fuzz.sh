#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang into build-fuzz/, replays the kept regression
# inputs (fuzz/regressions/<target>/), then fuzzes each target for --seconds S (default 30)
# from the seeds in fuzz/corpus/<target>/ (the growing corpus stays in build-fuzz/corpus/), with
# fuzz/dict/<target>.dict where there is one (field names a mutation would rarely spell).
# Exit 1 on a crash, leak, timeout (10 s per input) or an input above 2 GiB of memory; the
# reproducer is left in build-fuzz/artifacts/. Usage: fuzz.sh [--seconds S] [--only TARGET]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
seconds=30
targets=(home_xml obj_model image home_zip config_json session_json experiment_json recording)
while (($#)); do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --only) targets=("$2"); shift 2 ;;
    *) echo "fuzz.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ missing: run scripts/setup.sh" >&2; exit 1; }
out=build-fuzz
CC=clang CXX=clang++ cmake -S fuzz -B "$out" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$out" -j"${TOPONAV_JOBS:-2}" >/dev/null
mkdir -p "$out/artifacts"
total=0
for t in "${targets[@]}"; do
  bin="$out/fuzz_$t"
  if compgen -G "fuzz/regressions/$t/*" >/dev/null; then
    "$bin" -timeout=10 -rss_limit_mb=2048 fuzz/regressions/"$t"/* >/dev/null 2>"$out/$t.regressions.log" ||
      { echo "fuzz.sh: $t: a kept regression input fails again:" >&2; tail -30 "$out/$t.regressions.log" >&2; exit 1; }
  fi
  mkdir -p "$out/corpus/$t"
  dict=()
  [[ -f "fuzz/dict/$t.dict" ]] && dict=(-dict="fuzz/dict/$t.dict")
  if ! "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 "${dict[@]}" \
      -artifact_prefix="$out/artifacts/$t-" "$out/corpus/$t" "fuzz/corpus/$t" >"$out/$t.log" 2>&1; then
    echo "fuzz.sh: $t found a failure (reproducer in $out/artifacts/):" >&2
    grep -m1 -A25 "ERROR\|==ERROR\|deadly signal\|timeout\|out-of-memory" "$out/$t.log" >&2 || tail -40 "$out/$t.log" >&2
    exit 1
  fi
  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/$t.log")"
  total=$((total + ${runs:-0}))
  echo "fuzz.sh: $t: ${runs:-?} executions in ${seconds} s, no failure"
done
echo "fuzz.sh: ${total} executions over ${#targets[@]} targets, no failure"
