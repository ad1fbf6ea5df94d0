#!/usr/bin/env bash
# The force loop's benchmark (issue #6): the simulated device's 1 kHz servo loop in a client that
# flies a real match on loopback DDS, once with the machine otherwise idle but for the host
# (and one bot inside it), once with BOTS more players in their own processes, and once more so
# with the servo thread at normal priority (the same run; ratios printed), each SECONDS long. Prints the servo rate and period (mean, p99, max), and the delay
# from a tension change on the host to the force at the device: the feed's transit (DDS source
# timestamp to the client's take) plus the force model's lag behind the fed tension (the lag
# that best lines the displayed force up with beta_F x the fed tension in the force log).
# usage: bench/haptic_bench.sh [SECONDS] [BOTS]     (after scripts/test.sh built it)
set -eu
S=${1:-60}; B=${2:-3}; D=${KENKA_BENCH_DOMAIN:-41}
K=${KENKA:-build/release/kenka}
export KENKA_ASSETS=${KENKA_ASSETS:-$PWD/assets}
W=$(mktemp -d)
run() {  # run NAME BOTS [JOIN OPTIONS]
  local name=$1 bots=$2 extra=""
  # Two slots at the least: with no bot processes, a flier bot inside the host.
  [ "$bots" -eq 0 ] && extra="--bots flier"
  "$K" host --slots $((bots > 0 ? bots + 1 : 2)) $extra --id hb --domain "$D" --seconds "$S" --manja 0 --json > "$W/$name-host.jsonl" &
  local h=$!
  local kinds=(fighter flier chaos)
  for i in $(seq 1 "$bots"); do "$K" bot --kind "${kinds[$((i % 3))]}" --domain "$D" --json > "$W/$name-bot$i.json" & done
  "$K" join --device sim --force-scale 0.01 --force-log "$W/$name-force.csv" --domain "$D" --json ${3:-} > "$W/$name-join.json"
  wait $h
  wait
}
run idle 0
run loaded "$B"
run normal "$B" "--servo-priority 0"
python3 - "$W" "$S" "$B" <<'PY'
import csv, json, sys
w, secs, bots = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
def lag_ms(path, beta=0.01):
    t, f, want = [], [], []
    for r in csv.DictReader(open(path)):
        t.append(float(r['t_s'])); f.append(float(r['force_n'])); want.append(beta * float(r['feed_tension_n']))
    # Past the soft start and before the end (1 ms rows): the lag minimising the squared difference.
    a, b = 3000, len(f) - 3000
    best = min(range(0, 60), key=lambda L: sum((f[i] - want[i - L]) ** 2 for i in range(a, b, 3)))
    return best
out = {}
names = {"idle": "host only", "loaded": f"host + {bots} bot processes", "normal": f"host + {bots} bots, servo at normal priority"}
for name in names:
    j = json.loads(open(f"{w}/{name}-join.json").read())["force_loop"]
    j["lag_ms"] = lag_ms(f"{w}/{name}-force.csv")
    out[name] = j
    print(f"{name:6s} ({names[name]}): servo "
          f"{j['servo_rate_hz']:.2f} Hz (mean period {j['period_mean_ms']:.4f} ms), p99 {j['period_p99_ms']:.3f} ms, "
          f"max {j['period_max_ms']:.2f} ms, periods over 1.5 ms {j['overruns']}, real-time {j['realtime']}; "
          f"feed transit p50 {j['feed_transit_p50_ms']:.2f} ms, p99 {j['feed_transit_p99_ms']:.2f} ms; "
          f"force lags the fed tension by {j['lag_ms']} ms")
i, l = out["idle"], out["loaded"]
n = out["normal"]
print(f"loaded / idle: rate {l['servo_rate_hz'] / i['servo_rate_hz']:.4f}, p99 {l['period_p99_ms'] / i['period_p99_ms']:.2f}x; "
      f"normal priority / real-time (loaded): rate {n['servo_rate_hz'] / l['servo_rate_hz']:.4f}, p99 {n['period_p99_ms'] / l['period_p99_ms']:.2f}x")
print(f"tension change on the host to force at the device (loaded): {l['feed_transit_p50_ms'] + l['lag_ms']:.1f} ms p50 "
      f"({l['feed_transit_p50_ms']:.2f} transit + {l['lag_ms']} model), {l['feed_transit_p99_ms'] + l['lag_ms']:.1f} ms p99")
PY
rm -rf "$W"
