# A bot killed with SIGKILL mid-match: the host goes on, marks it disconnected (its DDS lease
# runs out: 2 s in assets/dds/loopback.xml), and the match ends normally (issue #5).
TEST=killed_bot; D=12
source "$(dirname "$0")/common.sh"
start host.jsonl "$KENKA" host --slots 3 --id net-t2 --domain $D --seconds 20 --manja 0 --json
H=$LAST
start bot-1.json "$KENKA" bot --kind flier --name steady --domain $D --json; B1=$LAST
sleep 0.5
start bot-2.json "$KENKA" bot --kind fighter --name doomed --domain $D --json; B2=$LAST
start bot-3.json "$KENKA" bot --kind flier --name other --domain $D --json; B3=$LAST
wait_until 30 "the match did not start with the three bots" grep -q '"started"' host.jsonl
sleep 6
kill -9 $B2
wait_for $H 60 || fail "the host failed"
wait_for $B1 20 || fail "a bot failed"
wait_for $B3 20 || fail "a bot failed"
check "any(l['event'] == 'left' and l['name'] == 'doomed' for l in lines)" host.jsonl "the killed bot was marked disconnected"
check "[l['tick'] for l in lines if l['event'] == 'left'][0] < 120 * 13" host.jsonl "within a few seconds of the kill"
check "last['event'] == 'result' and any(l['event'] == 'end' for l in lines)" host.jsonl "the match ended normally"
check "all(p['connected'] == (p['name'] != 'doomed') for p in last['players'])" host.jsonl "only the killed bot is disconnected"
check "last['why_over'] == 'the match is over'" bot-1.json "the other bots played to the end"
echo "ok: a killed bot is marked disconnected, the match ends normally"
