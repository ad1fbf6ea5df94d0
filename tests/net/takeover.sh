# A rejoin by challenge (issue #33): `kenka join` keeps what a rejoin needs (mode 0600, in the
# state folder); a second `kenka join --rejoin MATCH` from another process proves the key and
# takes the kite; the first client is told by an event, says so and exits with status 4; the
# host logs the takeover; the new client plays to the end.
TEST=takeover; D=20
source "$(dirname "$0")/common.sh"
export XDG_STATE_HOME="$PWD/state"
start host.jsonl "$KENKA" host --bots flier --slots 2 --id net-t20 --domain $D --seconds 20 --json
H=$LAST
start first.log "$KENKA" join --name alice --domain $D --no-view --device sim
F=$LAST
wait_until 30 "the first client did not join" grep -q "to take your kite back" first.log
f="$XDG_STATE_HOME/kenka/rejoin-net-t20.json"
[ -f "$f" ] || fail "no rejoin file at $f"
[ "$(stat -c %a "$f")" = "600" ] || fail "the rejoin file is mode $(stat -c %a "$f"), not 600"
# Others able to read it: refused, naming the file.
chmod 644 "$f"
"$KENKA" join --rejoin net-t20 --domain $D --no-view > open.log 2>&1 && fail "a rejoin file others can read was used"
grep -q "others can read it" open.log || fail "the refusal does not say the file is readable by others"
chmod 600 "$f"
sleep 3
start second.json "$KENKA" join --rejoin net-t20 --domain $D --no-view --device sim --json
S=$LAST
wait_for $F 30; rc=$?
[ $rc -eq 4 ] || fail "the first client exited $rc, not 4 (taken over)"
grep -q "your kite was taken over at" first.log first.log.err || fail "the first client did not say its kite was taken over"
wait_for $S 40 || fail "the rejoined client failed"
wait_for $H 40 || fail "the host failed"
check "any(l['event'] == 'taken_over' and l['player'] == 1 for l in lines)" host.jsonl "the host logged the takeover"
check "last['joins']['challenges'] >= 1 and last['joins']['takeovers'] == 1" host.jsonl "by a challenge"
check "last['why_over'] == 'the match is over' and last['player'] == 1 and not last['taken_over']" second.json "the rejoined client played player 1 to the end"
check "last['players'][1]['connected'] and last['players'][1]['name'] == 'alice'" host.jsonl "alice stayed in the match"
echo "ok: a rejoin by challenge took the kite; the first client was told and left with status 4"
