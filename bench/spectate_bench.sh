#!/usr/bin/env bash
# The spectator stream's benchmark (issue #7): a host with PLAYERS bots inside it plays on
# loopback DDS while `kenka spectate` renders it at SIZE and 30 fps to its HTTP stream, and a
# viewer reads 300 frames; prints the spectator's frame rate, draw and encode times, the
# snapshot-to-frame delay, the stream's delay to the viewer (publish to receive, one machine's
# monotonic clock), and the host's late ticks against a run without a spectator (same run).
# usage: bench/spectate_bench.sh [PLAYERS] [SIZE] [SECONDS]    (after scripts/test.sh built it)
set -eu
N=${1:-8}; SIZE=${2:-1280x720}; S=${3:-25}; D=${KENKA_BENCH_DOMAIN:-42}; PORT=${KENKA_BENCH_PORT:-18442}
K=${KENKA:-build/release/kenka}; R=${MJPEG_READER:-build/release/tests/kenka_mjpeg_reader}
export KENKA_ASSETS=${KENKA_ASSETS:-$PWD/assets} MESA_SHADER_CACHE_DISABLE=true
W=$(mktemp -d)
bots=$(python3 -c "print(','.join(['fighter','flier'][i % 2] for i in range($N)))")
"$K" host --slots "$N" --bots "$bots" --id sb --domain "$D" --seconds "$S" --json > "$W/alone.jsonl"
"$K" host --slots "$N" --bots "$bots" --id sb --domain "$D" --seconds "$S" --json > "$W/host.jsonl" &
H=$!
"$K" spectate --http 127.0.0.1:$PORT --size "$SIZE" --fps 30 --domain "$D" --json > "$W/spectate.json" &
for i in $(seq 1 60); do "$R" page $PORT > /dev/null 2>&1 && break; sleep 0.5; done
sleep 5
"$R" read $PORT 300 > "$W/read.json"
wait $H
wait
python3 - "$W" "$N" "$SIZE" <<'PY'
import json, sys
w, n, size = sys.argv[1], sys.argv[2], sys.argv[3]
last = lambda f: [json.loads(l) for l in open(f) if l.strip().startswith('{')][-1]
a, h, s, r = last(w + "/alone.jsonl"), last(w + "/host.jsonl"), last(w + "/spectate.json"), last(w + "/read.json")
print(f"{n} players, {size} at 30 fps asked: spectator {s['fps']:.1f} fps ({s['late_frames']} late), draw p50 {s['draw_p50_ms']:.1f} ms "
      f"p99 {s['draw_p99_ms']:.1f} ms, JPEG {s['encode_p50_ms']:.1f} ms; snapshot to frame p50 {s['snapshot_to_frame_p50_ms']:.1f} ms, "
      f"p99 {s['snapshot_to_frame_p99_ms']:.1f} ms; stream publish to viewer p50 {r['delay_p50_ms']:.2f} ms, p99 {r['delay_p99_ms']:.2f} ms")
print(f"host late ticks: {h['late_ticks']} of {h['ticks']} with the spectator, {a['late_ticks']} of {a['ticks']} without; "
      f"tick period p99 {h['tick_period_p99_ms']:.1f} ms against {a['tick_period_p99_ms']:.1f} ms")
PY
rm -rf "$W"
