# A rogue written with Python's `cyclonedds` (issue #33): its snapshot reader's octets are uint8
# (the type that crashed the host in Debian's Cyclone DDS 0.10.2 type lookup: kenka's topics
# now carry no XTypes type information, so the host never looks a peer's type up), it sends a
# join request with a 1 MB name (the IDL bounds names to 32: DDS drops it) and a thousand more.
# The host lives, plays the match to the end and counts the flood; a bot plays on.
TEST=python_rogue; D=23
source "$(dirname "$0")/common.sh"
need_python_peer
start host.jsonl "$KENKA" host --bots flier --slots 2 --id net-t23 --domain $D --seconds 15 --json
H=$LAST
start bot.json "$KENKA" bot --kind flier --name steady --domain $D --json
B=$LAST
wait_until 30 "the match did not start" grep -q '"started"' host.jsonl
export CYCLONEDDS_URI="file://$KENKA_ASSETS/dds/loopback.xml"
"$VENV/bin/python" "$(dirname "$0")/python_rogue.py" "$KENKA_IDL" $D net-t23 > rogue.json 2> rogue.err || fail "the Python rogue failed"
wait_for $H 60; rc=$?
[ $rc -eq 0 ] || fail "the host exited $rc (139: the type-lookup crash)"
wait_for $B 30 || fail "the bot failed"
check "last['announced'] and last['join_requests'] == 1001 and last['snapshots_read'] > 10" rogue.json "the rogue read the match with its uint8 type and sent its requests"
check "last['event'] == 'result' and last['ticks'] == 1800" host.jsonl "the host played the match to its end"
check "last['joins']['requests'] + last['joins']['flood'] >= 100 and last['joins']['accepted'] == 1" host.jsonl "the flood was counted; only the bot joined"
check "not any(len(l.get('name', '')) > 32 for l in lines)" host.jsonl "no name over 32 bytes reached the host's log"
check "last['why_over'] == 'the match is over'" bot.json "the bot played on to the end"
echo "ok: the host outlived the mistyped reader, the 1 MB name and the flood"
