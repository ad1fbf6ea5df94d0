#!/usr/bin/env bash
# How many hosted 8-player matches one machine serves at 120 Hz (issue #36): `kenka serve
# --matches N` for each N given, each match 8 in-host bots (fighters and fliers, the standard
# match's four kites on 100 m lines, on the meadow as a host makes it), for S seconds of match.
# The compute limit beside it, in the same run: the machine's cores times one such match's
# real-time factor alone (`kenka match` with the same config on one core, 5 s and 5 + S s
# timed, the difference taken so that the world's making and the wind's spin-up cancel).
# Prints per N: the worst match's tick period p99, the late ticks of all, the step's mean and
# p99, the CPU the process used, and whether every match held 120 Hz (p99 <= 8.5 ms, late
# ticks under 0.1 %).
# usage: bench/serve_capacity.sh [SECONDS] [N...]   (default 30 s; 1 2 4 8 16 24 32)
set -eu
S=${1:-30}; shift || true
NS=("$@"); [ ${#NS[@]} -gt 0 ] || NS=(1 2 4 8 16 24 32)
D=${KENKA_BENCH_DOMAIN:-42}
K=${KENKA:-build/release/kenka}
export KENKA_ASSETS=${KENKA_ASSETS:-$PWD/assets}
W=$(mktemp -d)
export XDG_STATE_HOME="$W/state" XDG_DATA_HOME="$W/data"
KITES=rectangle,diamond,yakko,rokkaku
cat > "$W/rotation.txt" <<ROT
[std]
arena meadow
slots 8
fill fighter,flier after 0
kites $KITES
line 100
seconds $S
ROT
alone() {  # seconds of wall time for a match of $1 s, on one core
  local t0 t1
  t0=$(date +%s.%N)
  taskset -c 0 "$K" match --bots fighter,flier,fighter,flier,fighter,flier,fighter,flier --kites $KITES \
    --line 100 --threads 1 --seconds "$1" > /dev/null
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
short=$(alone 5); long=$(alone $((5 + S)))
cores=$(nproc)
echo "one match alone: $(echo "$S / ($long - $short)" | bc -l | cut -c1-5)x real time on one core; $cores cores" >&2
echo "$S $long $short $cores" > "$W/alone"
for n in "${NS[@]}"; do
  cpu0=$(awk '{print $14 + $15}' /proc/self/stat)
  "$K" serve --matches "$n" --rotation "$W/rotation.txt" --domain "$D" --json > "$W/serve-$n.jsonl" 2> "$W/serve-$n.err" &
  P=$!
  # Until every one of the first N matches has its result, then stop at once (two signals:
  # the next round's matches have begun).
  until [ "$(grep -c '"event":"result"' "$W/serve-$n.jsonl")" -ge "$n" ]; do
    sleep 0.5
    kill -0 $P 2>/dev/null || { echo "kenka serve --matches $n died" >&2; cat "$W/serve-$n.err" >&2; exit 1; }
  done
  cpu=$(awk '{print $14 + $15}' /proc/$P/stat)
  echo "$cpu" > "$W/cpu-$n"
  kill -TERM $P; sleep 0.2; kill -TERM $P; wait $P || true
  echo "N=$n done" >&2
done
python3 - "$W" "$S" "${NS[@]}" <<'PY'
import json, sys, os
w, S, ns = sys.argv[1], float(sys.argv[2]), [int(x) for x in sys.argv[3:]]
s, long_, short, cores = open(f"{w}/alone").read().split()
rtf = float(s) / (float(long_) - float(short))
limit = int(cores) * rtf
hz = os.sysconf("SC_CLK_TCK")
print(f"one match alone: {rtf:.2f}x real time on one core; the compute limit {int(cores)} x {rtf:.2f} = {limit:.1f} matches")
print("| matches | worst p99 tick period ms | late ticks % | step mean ms | step p99 ms (worst) | CPU % of the machine | holds 120 Hz |")
print("|---|---|---|---|---|---|---|")
best = 0
for n in ns:
    rs = [json.loads(l) for l in open(f"{w}/serve-{n}.jsonl") if '"event":"result"' in l][:n]
    worst = max(r["tick_period_p99_ms"] for r in rs)
    ticks = sum(r["ticks"] for r in rs)
    late = sum(r["late_ticks"] for r in rs)
    step = sum(r["step_mean_ms"] for r in rs) / len(rs)
    step99 = max(r["step_p99_ms"] for r in rs)
    wall = S + 2.0  # the matches' length and their start
    cpu = int(open(f"{w}/cpu-{n}").read()) / hz
    ok = worst <= 8.5 and late / ticks < 0.001
    if ok: best = max(best, n)
    print(f"| {n} | {worst:.2f} | {100.0 * late / ticks:.3f} | {step:.2f} | {step99:.2f} | {100.0 * cpu / wall / int(cores):.0f} | {'yes' if ok else 'no'} |")
print(f"held at 120 Hz: up to {best} matches of those tried; the goal: >= {0.7 * limit:.1f} (0.7 of the limit) and >= 8")
PY
