#!/usr/bin/env bash
# Builds the libFuzzer harnesses (the fuzz preset: clang, ASan + UBSan; tests/fuzz/README.md) and
# runs each for a bounded time over a copy of its seed corpus, in build/fuzz. Prints each
# harness's executions per second; exits 1 if any harness found a crash, a hang, an
# out-of-memory or a leak, and says where the input that did it was saved
# (build/fuzz/crashes/<harness>/). tests/fuzz/corpus is never written to.
# Usage: scripts/fuzz.sh [seconds] [harness...]    seconds: per harness (default 30);
#        harnesses: replay keyframe config kite arena pgm snapshot idl browser_control picture result rotation (default all)
# FUZZ_JOBS sets the build's parallel jobs (default: the number of cores).
set -euo pipefail
cd "$(dirname "$0")/.."
root_dir="$(pwd)"

all=(replay keyframe config kite arena pgm snapshot idl browser_control picture result rotation)
seconds="${1:-30}"
if [ $# -gt 0 ]; then shift; fi
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ]; then
  echo "fuzz.sh: seconds must be a whole number above 0, got '$seconds'" >&2
  echo "usage: scripts/fuzz.sh [seconds] [harness...]   (harnesses: ${all[*]})" >&2
  exit 2
fi
harnesses=("$@")
if [ ${#harnesses[@]} -eq 0 ]; then harnesses=("${all[@]}"); fi
for h in "${harnesses[@]}"; do
  if [[ " ${all[*]} " != *" $h "* ]]; then
    echo "fuzz.sh: no harness '$h' (harnesses: ${all[*]})" >&2
    exit 2
  fi
done

scripts/install-deps.sh
echo "== configure (fuzz)"
cmake --preset fuzz >/dev/null
echo "== build (fuzz: the harnesses only)"
cmake --build --preset fuzz --target kenka_fuzz -j "${FUZZ_JOBS:-$(nproc)}"

build="$root_dir/build/fuzz"
bin="$build/tests/fuzz"
# A UBSan report stops the run (-fno-sanitize-recover) with its stack.
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"

found=0
summary=()
for h in "${harnesses[@]}"; do
  corpus="$build/corpus/$h"    # the working copy: libFuzzer adds what it finds here
  crashes="$build/crashes/$h"  # crash-*, timeout-*, oom-*, leak-*, slow-unit-*
  work="$build/work/$h"        # the harness's working directory
  log="$build/logs/$h.log"
  rm -rf "$corpus" "$work"
  mkdir -p "$corpus" "$crashes" "$work" "$build/logs"
  if [ -d "tests/fuzz/corpus/$h" ]; then cp -R "tests/fuzz/corpus/$h/." "$corpus/"; fi
  seeds=$(find "$corpus" -type f | wc -l)
  before=$(find "$crashes" -maxdepth 1 -type f -printf '%f\n' | sort)
  echo "== fuzz $h: ${seconds} s from $seeds seeds (log: build/fuzz/logs/$h.log)"
  rc=0
  (cd "$work" && "$bin/${h}_fuzz" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$crashes/" "$corpus") >"$log" 2>&1 || rc=$?
  after=$(find "$crashes" -maxdepth 1 -type f -printf '%f\n' | sort)
  new=$(comm -13 <(echo "$before") <(echo "$after") | grep -v '^$' || true)

  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || true)
  eps=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || true)
  if [ -z "$eps" ]; then  # no final stats (a crash): the last status line's
    eps=$(grep -o 'exec/s: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || true)
  fi
  cov=$(grep -o 'cov: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || true)
  units=$(find "$corpus" -type f | wc -l)
  line="$h: ${eps:-?} exec/s (${runs:-?} runs, coverage ${cov:-?}, corpus $seeds -> $units)"
  bad=$(echo "$new" | grep -v '^slow-unit-' | grep -v '^$' || true)
  if [ "$rc" -ne 0 ] || [ -n "$bad" ]; then
    found=1
    line="$line: FOUND (exit $rc)"
    for f in $new; do line="$line"$'\n'"    saved: build/fuzz/crashes/$h/$f"; done
    reason=$(grep -m1 -E 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|==[0-9]+== ?ERROR|deadly signal|uncaught exception' "$log" || true)
    [ -n "$reason" ] && line="$line"$'\n'"    $reason"
  else
    line="$line: ok"
    for f in $new; do line="$line"$'\n'"    slow input: build/fuzz/crashes/$h/$f"; done
  fi
  echo "$line"
  summary+=("$line")
done

echo "== summary (${seconds} s each)"
printf '%s\n' "${summary[@]}"
if [ "$found" -ne 0 ]; then
  echo "fuzz.sh: a harness found a problem; reproduce with build/fuzz/tests/fuzz/<harness>_fuzz <saved input>" >&2
  exit 1
fi
