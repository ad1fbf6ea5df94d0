#!/usr/bin/env bash
# The network benchmark (issue #5): a host and N `kenka bot` processes on loopback DDS play a
# match; prints the host's tick-time distribution, each client's input-to-snapshot latency, its
# payload received (snapshots and haptic feed: what `--budget` bounds), and the loopback
# interface's bytes per client (every packet of the match: RTPS headers, inputs, acknowledgements,
# discovery, both ways) measured from /proc/net/dev.
# usage: bench/net_bench.sh [PLAYERS] [SECONDS] [SNAPSHOT_HZ]   (after scripts/test.sh built it)
# KENKA_HOST_ARGS and KENKA_BOT_ARGS add options to the host's and every bot's command line
# (say KENKA_BOT_ARGS="--input-lead 1000" for inputs sent as soon as each snapshot comes).
set -eu
N=${1:-8}; S=${2:-20}; SNAP=${3:-60}; D=${KENKA_BENCH_DOMAIN:-40}
K=${KENKA:-build/release/kenka}
export KENKA_ASSETS=${KENKA_ASSETS:-$PWD/assets}
W=$(mktemp -d)
lo() { awk '/^ *lo:/ {print $2}' /proc/net/dev; }
before=$(lo)
"$K" host --slots "$N" --id bench --domain "$D" --seconds "$S" --snapshot "$SNAP" --manja 0 ${KENKA_HOST_ARGS:-} --json > "$W/host.jsonl" &
H=$!
kinds=(fighter flier flier chaos)
for i in $(seq "$N"); do "$K" bot --kind "${kinds[$((i % 4))]}" --domain "$D" ${KENKA_BOT_ARGS:-} --json > "$W/bot$i.json" & done
wait $H
wait
after=$(lo)
python3 - "$W" "$N" "$((after - before))" "$SNAP" <<'PY'
import json, sys, glob
w, n, lo_bytes, snap = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
host = [json.loads(l) for l in open(w + "/host.jsonl")][-1]
bots = [json.loads(open(f).read()) for f in sorted(glob.glob(w + "/bot*.json"))]
secs = host["seconds"]
p50 = sorted(b["latency_p50_ms"] for b in bots)
p99 = sorted(b["latency_p99_ms"] for b in bots)
pay = sum(b["snapshot_bytes_per_s"] for b in bots) / len(bots)
hap = sum(b.get("haptic_bytes_per_s", 0) for b in bots) / len(bots)
most = max(b["snapshot_bytes_per_s"] + b.get("haptic_bytes_per_s", 0) for b in bots)
late = sorted(b.get("late_inputs", 0) for b in bots)
lead = sorted(b.get("input_lead_ms", 0) for b in bots)
print(f"players {n}, snapshots {snap} Hz, {secs:.1f} s of match")
print(f"host tick period mean {host['tick_period_mean_ms']:.3f} ms, p99 {host['tick_period_p99_ms']:.2f} ms, "
      f"late ticks {host['late_ticks']} of {host['ticks']}, ticks run again with finer substeps {host['refined_ticks']}")
print(f"host step mean {host['step_mean_ms']:.2f} ms, p99 {host['step_p99_ms']:.2f} ms; snapshots sent "
      f"{host.get('snapshot_phase_ms', 0):.2f} ms into the tick at the end")
print(f"input to snapshot: p50 {p50[len(p50)//2]:.1f} ms (median client), p99 {p99[len(p99)//2]:.1f} ms "
      f"(median client), worst client p99 {p99[-1]:.1f} ms")
print(f"inputs late at the host: median client {late[len(late)//2]}, most {late[-1]}; "
      f"lead at the end {lead[0]:.1f}-{lead[-1]:.1f} ms")
print(f"payload per client: snapshots {pay * 8 / 1000:.0f} kbit/s, with the haptic feed {(pay + hap) * 8 / 1000:.0f} "
      f"kbit/s (most {most * 8 / 1000:.0f})")
print(f"loopback bytes per client "
      f"{lo_bytes / n / secs * 8 / 1000:.0f} kbit/s (everything, both ways)")
PY
rm -rf "$W"
