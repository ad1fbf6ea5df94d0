#!/usr/bin/env bash
# The lobby across hosts (issue #36): 3 `kenka serve` processes of 2 matches each start at once,
# and a `kenka list` started with them, listening WAIT seconds, must see all 6 matches; for each
# WAIT given (default 0.5 1 1.5 2), ROUNDS times, it prints how many it saw and how long the
# list took to see the last of them (its first sight of each, from the list's start).
# usage: bench/lobby_bench.sh [ROUNDS] [WAIT...]   (after scripts/test.sh built it)
set -eu
R=${1:-3}; shift || true
WAITS=("$@"); [ ${#WAITS[@]} -gt 0 ] || WAITS=(0.5 1 1.5 2)
D=${KENKA_BENCH_DOMAIN:-43}
K=${KENKA:-build/release/kenka}
export KENKA_ASSETS=${KENKA_ASSETS:-$PWD/assets}
W=$(mktemp -d)
export XDG_STATE_HOME="$W/state" XDG_DATA_HOME="$W/data"
printf '[lobby]\nslots 4\nseconds 60\n' > "$W/rotation.txt"
for wait in "${WAITS[@]}"; do
  for r in $(seq "$R"); do
    pids=()
    for s in 1 2 3; do
      "$K" serve --matches 2 --rotation "$W/rotation.txt" --domain "$D" > "$W/serve-$s.log" 2>&1 &
      pids+=($!)
    done
    "$K" list --domain "$D" --wait "$wait" --json > "$W/list-$wait-$r.json"
    for p in "${pids[@]}"; do kill -TERM "$p"; done
    for p in "${pids[@]}"; do wait "$p" || true; done
  done
done
python3 - "$W" "$R" "${WAITS[@]}" <<'PY'
import json, sys
w, r, waits = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
print("| list's wait s | matches seen (of 6), each round | all 6 seen |")
print("|---|---|---|")
for wt in waits:
    seen = [len(json.load(open(f"{w}/list-{wt}-{i}.json"))) for i in range(1, r + 1)]
    print(f"| {wt} | {', '.join(map(str, seen))} | {'yes' if all(s == 6 for s in seen) else 'no'} |")
PY
