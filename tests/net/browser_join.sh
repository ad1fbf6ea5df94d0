# The browser as the player's device and view (issue #32): `kenka join --device browser` serves
# its view; headless Chromium, driven through the DevTools protocol (cdp.py), opens it and sees
# the waiting screen with the roster, then (once a bot has joined and the match started) the
# live picture; it presses keys, and the replay shows the player's hand moved by exactly what
# they map to (6 x 5 mm across, 4 x 5 mm up); at the end the page's result shows the host's
# scores. Where Chromium is not installed the test exits 77 (skipped), saying so.
TEST=browser_join; D=18; PORT=18418
source "$(dirname "$0")/common.sh"
BROWSER=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$BROWSER" ]; then
  echo "SKIP: Chromium is not installed (scripts/install-deps.sh could not install it): nothing to drive the page"
  exit 77
fi
start host.jsonl "$KENKA" host --slots 3 --bots flier --start-when-full --id net-b1 --domain $D --seconds 16 \
  --record match.kenkarpl --json
H=$LAST
start join.txt kenka_render join --device browser --view 127.0.0.1:$PORT --name pilot --domain $D
J=$LAST
wait_until 20 "the join never printed its view's address" grep -q "your view: http://127.0.0.1:$PORT/" join.txt
timeout 150 python3 "$(dirname "$0")/cdp.py" "$BROWSER" "http://127.0.0.1:$PORT/" \
  "$KENKA" bot --kind flier --name robo --domain $D --json > page.json 2> page.err || fail "the browser's part failed: $(tail -n 3 page.err)"
wait_for $H 60 || fail "the host failed"
wait_for $J 90 || fail "the join failed"
check "last['waiting_text'] == 'waiting for 1 more player'" page.json "the waiting screen said how many it waits for"
check "any('pilot (you)' in r for r in last['roster']) and any('flier 1' in r for r in last['roster']) and any('a free slot' in r for r in last['roster'])" page.json "the waiting screen showed the roster, the free slot as one"
check "'this page is your device' in last['help']" page.json "the page said it is the device, with its keys"
# The keys reached the match: the hand's device position at the end, from the replay.
T=$(py "last['ticks']" host.jsonl)
"$KENKA" replay seek match.kenkarpl --tick $((T - 1)) --json > seek.json || fail "replay seek failed"
P=$(py "[i for i, p in enumerate(next(l for l in lines if l.get('event') == 'result')['players']) if p['name'] == 'pilot'][0]" host.jsonl)
check "abs(last['kites'][$P]['workspace_m'][0] - 0.030) < 1e-4 and abs(last['kites'][$P]['workspace_m'][2] - 0.020) < 1e-4" seek.json \
  "the replay has the player's hand where the keys put it (30 mm across, 20 mm up)"
# The result screen shows the host's scores.
python3 - host.jsonl page.json <<'PY' || fail "the page's result does not match the host's scores"
import json, sys
host = [json.loads(l) for l in open(sys.argv[1]) if l.strip().startswith("{")]
result = next(l for l in host if l.get("event") == "result")
page = json.loads(open(sys.argv[2]).read().strip().splitlines()[-1])
for p in result["players"]:
    want = f"{p['name']}: {p['score']:.1f} points"
    if not any(want in row for row in page["places"]):
        sys.exit(f"{want!r} not in the page's places {page['places']}")
PY
echo "ok: waiting screen with the roster, the live picture, keys to the hand (in the replay), the host's scores on the result screen"
