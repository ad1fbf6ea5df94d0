# A second host announcing the same match id (issue #33): the first host's clients stay with it
# (they are bound to its participant and key) and play to the end; both hosts warn of the
# other; a new client asked to join that id is told that two hosts announce it and to pin one.
TEST=dup_host; D=22
source "$(dirname "$0")/common.sh"
start first.jsonl "$KENKA" host --slots 2 --id net-t22 --domain $D --seconds 16 --json
H1=$LAST
start bot-1.json "$KENKA" bot --kind flier --name a --domain $D --json; B1=$LAST
start bot-2.json "$KENKA" bot --kind fighter --name b --domain $D --json; B2=$LAST
wait_until 30 "the first match did not start" grep -q '"started"' first.jsonl
start second.jsonl "$KENKA" host --bots flier --slots 2 --id net-t22 --domain $D --seconds 30 --json
H2=$LAST
wait_until 20 "the first host did not warn of the second" grep -q '"rival_host"' first.jsonl
wait_until 20 "the second host did not warn of the first" grep -q '"rival_host"' second.jsonl
"$KENKA" bot --name late --domain $D --match net-t22 --timeout 3 > late.log 2>&1 && fail "a new client joined an id two hosts announce"
grep -q "announced by 2 hosts" late.log || fail "the new client was not told two hosts announce the match"
wait_for $B1 40 || fail "bot a failed"
wait_for $B2 40 || fail "bot b failed"
wait_for $H1 40 || fail "the first host failed"
kill $H2
check "last['why_over'] == 'the match is over' and last['dropped']['rival_announcements'] > 0" bot-1.json "bot a stayed with its host to the end"
check "last['why_over'] == 'the match is over'" bot-2.json "bot b stayed with its host to the end"
check "last['rival_hosts'] == 1" first.jsonl "the first host counted the other"
echo "ok: the clients stayed with their host; both hosts warned"
