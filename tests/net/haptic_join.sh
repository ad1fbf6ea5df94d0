# A player with the simulated device joins a hosted match over DDS and flies 30 s; the force its
# device displayed tracks the host's tension at its hand times beta_F (issue #6). The host's
# tension comes from its own replay, re-simulated by `kenka replay seek`, not from the feed.
# A second client plays through the PHANTOM backend on the fake HD library (its own scheduler
# thread at 1 kHz), so that the whole dlopen path runs in a real match.
TEST=haptic_join; D=16
source "$(dirname "$0")/common.sh"
BETA=0.01
start host.jsonl "$KENKA" host --slots 3 --bots flier --id net-h1 --domain $D --seconds 30 --manja 0 --record m.kenkarpl --json
H=$LAST
start join.json kenka_render join --device sim --force-scale $BETA --force-log force.csv --domain $D --json
J=$LAST
FAKE_HD_THREAD=1 start phantom.json kenka_render join --device phantom --hd-library "$FAKE_HD" --name omni --domain $D --json
P=$LAST
wait_for $H 120 || fail "the host failed"
wait_for $J 20 || fail "the sim client failed"
wait_for $P 20 || fail "the phantom client failed"
check "last['why_over'] == 'the match is over' and last['force_loop']['feeds'] > 25 * 50" join.json "the sim client was fed all match"
check "last['force_loop']['servo_rate_hz'] > 500 and last['force_loop']['max_force_n'] <= last['force_loop']['clamp_n'] + 1e-9" join.json "its servo loop ran, within the clamp"
check "last['force_loop']['safety']['not_finite'] == 0 and last['force_loop']['safety']['cut'] == 0" join.json "no NaN, no cut"
check "last['why_over'] == 'the match is over' and last['force_loop']['servo_rate_hz'] > 500 and last['force_loop']['max_force_n'] > 0" phantom.json "the phantom client flew through the HD frames"
"$KENKA" replay verify m.kenkarpl > verify.log 2>&1 || fail "the replay does not verify"
P0=$(py "last['player']" join.json)
# Every 2 s from 4 s on: the host's hand tension at that tick, and the force displayed while the
# feed of that tick was the newest (its last servo tick, after the blend).
for tick in $(seq 480 240 3360); do
  "$KENKA" replay seek m.kenkarpl --tick $tick --json >> seek.jsonl || fail "seek $tick"
done
python3 - "$BETA" "$P0" <<'PY' || fail "the displayed force does not track beta_F x the host's tension"
import csv, json, sys
beta, p = float(sys.argv[1]), int(sys.argv[2])
rows = list(csv.DictReader(open('force.csv')))
# The safety stage seen from outside: no displayed force above the clamp (0.88 N) nor a step
# between servo ticks above the rate limit (0.88 / 25 N).
forces = [float(r['force_n']) for r in rows]
assert max(forces) <= 0.88 + 1e-4, f"force {max(forces)} N above the clamp"
jump = max(abs(a - b) for a, b in zip(forces, forces[1:]))
assert jump <= 0.88 / 25 + 1e-4, f"force stepped {jump} N in one tick"
print(f"{len(rows)} servo ticks logged, largest force {max(forces):.4f} N, largest step {jump:.5f} N")
last_by_feed = {}
for r in rows:
    last_by_feed[int(r['feed_tick'])] = float(r['force_n'])
worst, pairs = 0.0, 0
for line in open('seek.jsonl'):
    s = json.loads(line)
    tick, want = s['tick'], beta * s['kites'][p]['hand_tension_n']
    near = min(last_by_feed, key=lambda t: abs(t - tick))
    if abs(near - tick) > 2:
        continue
    got = last_by_feed[near]
    err = abs(got - want) / max(want, 1e-6)
    print(f"tick {tick}: host {want:.4f} N x beta, displayed {got:.4f} N ({100*err:.1f} %)")
    worst = max(worst, err); pairs += 1
assert pairs >= 10, f"only {pairs} ticks matched"
assert worst < 0.10, f"worst {100*worst:.1f} %"
PY
echo "ok: 30 s with a simulated device; force tracks beta_F x the host's hand tension; a PHANTOM (fake HD) flew too"
