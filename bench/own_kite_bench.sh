#!/usr/bin/env bash
# What a kite of one's own costs a join (issue #35): a host with one bot of its own and a free
# slot, and a `kenka bot` that takes it, ROUNDS times with the slot's kite and ROUNDS times with
# a kite of its own (the drawn yakko, design and picture, from a folder of its own), in turn, in
# the same run. Prints for each the bytes the client offered, the bytes on loopback for the whole
# round (every packet of the match: the offer, the picture to the spectator-less match's one
# client, snapshots), the time the join took and the time from the join to the first snapshot
# (which, with a kite of one's own, has the host make its match again at the start).
# usage: bench/own_kite_bench.sh [ROUNDS] [SECONDS]   (after scripts/test.sh built it)
set -eu
R=${1:-3}; S=${2:-3}; D=${KENKA_BENCH_DOMAIN:-41}
K=${KENKA:-build/release/kenka}
export KENKA_ASSETS=${KENKA_ASSETS:-$PWD/assets}
W=$(mktemp -d)
mkdir -p "$W/mine"
sed 's/^name .*/name sode/' "$KENKA_ASSETS/kites/drawn-yakko-tuned.kite" > "$W/mine/sode.kite"
cp "$KENKA_ASSETS/kites/drawn-yakko.png" "$W/mine/"
lo() { awk '/^ *lo:/ {print $2}' /proc/net/dev; }
for r in $(seq "$R"); do
  for kind in plain own; do
    extra=(); [ "$kind" = own ] && extra=(--kite "$W/mine/sode.kite")
    before=$(lo)
    "$K" host --bots flier --slots 2 --id bench-k --domain "$D" --seconds "$S" --json > "$W/host-$kind-$r.jsonl" &
    H=$!
    sleep 1
    "$K" bot --domain "$D" "${extra[@]}" --json > "$W/bot-$kind-$r.json"
    wait $H
    echo "$(( $(lo) - before ))" > "$W/lo-$kind-$r"
  done
done
python3 - "$W" "$R" <<'PY'
import json, sys, statistics as st
w, r = sys.argv[1], int(sys.argv[2])
rows = {}
for kind in ("plain", "own"):
    bots = [json.load(open(f"{w}/bot-{kind}-{i}.json")) for i in range(1, r + 1)]
    lo = [int(open(f"{w}/lo-{kind}-{i}").read()) for i in range(1, r + 1)]
    rows[kind] = dict(join=st.median(b["join_s"] for b in bots), first=st.median(b["first_snapshot_s"] for b in bots),
                      offer=st.median(b["kite"]["offer_bytes"] for b in bots),
                      pics=st.median(b["kite"]["picture_bytes"] for b in bots), lo=st.median(lo))
for kind, x in rows.items():
    print(f"{kind:5s}  offer {x['offer']:7.0f} B  picture received {x['pics']:7.0f} B  loopback {x['lo'] / 1e6:6.2f} MB  "
          f"join {x['join'] * 1000:6.0f} ms  join to first snapshot {x['first'] * 1000:6.0f} ms   (median of {r})")
p, o = rows["plain"], rows["own"]
print(f"a kite of one's own: +{(o['lo'] - p['lo']) / 1e3:.0f} kB on loopback, join x{o['join'] / p['join']:.2f}, "
      f"join to first snapshot +{(o['first'] - p['first']) * 1000:.0f} ms")
PY
rm -rf "$W"
