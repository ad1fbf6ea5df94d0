#!/usr/bin/env bash
# The player's view (issue #32): a host, a bot process beside it and `kenka join --device browser`
# on loopback, with headless Chromium (tests/net/cdp.py) as the player's page. Prints the view's
# frame rate at the page, its draw and JPEG times, and input to pixels: from a key's press in the
# page to the first picture after the state that shows the hand moved (the page's own clock: it
# covers the WebSocket both ways, the client's tick, the view's frame and the browser's decode),
# p50 and p99 over a key every 0.35 s.
# usage: bench/view_bench.sh [SIZE] [SECONDS]     (after scripts/test.sh built it)
set -eu
SIZE=${1:-960x540}; S=${2:-20}; D=${KENKA_BENCH_DOMAIN:-43}; PORT=${KENKA_BENCH_PORT:-18443}
K=${KENKA:-build/release/kenka}
export KENKA_ASSETS=${KENKA_ASSETS:-$PWD/assets} MESA_SHADER_CACHE_DISABLE=true
BROWSER=$(command -v chromium || command -v chromium-browser) || { echo "view_bench: needs Chromium" >&2; exit 2; }
W=$(mktemp -d)
"$K" host --slots 2 --start-when-full --id vb --domain "$D" --seconds $((S + 15)) --json > "$W/host.jsonl" &
H=$!
"$K" bot --kind fighter --domain "$D" --json > "$W/bot.json" &
B=$!
"$K" join --device browser --view 127.0.0.1:$PORT --view-size "$SIZE" --domain "$D" --json > "$W/join.json" &
J=$!
for i in $(seq 1 60); do curl -s -o /dev/null "http://127.0.0.1:$PORT/" 2>/dev/null && break; sleep 0.5; done
CDP=$PWD/tests/net/cdp.py
(cd "$W" && python3 "$CDP" latency "$BROWSER" "http://127.0.0.1:$PORT/" "$S" > page.json)
wait $H $B $J
python3 - "$W" "$SIZE" <<'PY'
import json, sys
w, size = sys.argv[1], sys.argv[2]
last = lambda f: [json.loads(l) for l in open(f) if l.strip().startswith('{')][-1]
page, join, host = last(w + "/page.json"), last(w + "/join.json"), last(w + "/host.jsonl")
lat = sorted(page["latency_ms"])
q = lambda p: lat[min(len(lat) - 1, int(p * (len(lat) - 1) + 0.5))] if lat else float("nan")
v = join["view"]
print(f"{size}: {page['fps']:.1f} pictures a second at the page; draw p50 {v['draw_p50_ms']:.1f} ms, p99 "
      f"{v['draw_p99_ms']:.1f} ms, JPEG p50 {v['encode_p50_ms']:.1f} ms; key to picture p50 {q(0.5):.0f} ms, "
      f"p99 {q(0.99):.0f} ms over {len(lat)} keys; host tick {host['tick_period_mean_ms']:.2f} ms mean, "
      f"{host['late_ticks']} of {host['ticks']} late")
PY
rm -rf "$W"
