# Late join: a client joining after the start gets the match and its events (the start, who
# joined before it) from the transient-local event topic (issue #5).
TEST=late_join; D=14
source "$(dirname "$0")/common.sh"
start host.log "$KENKA" host --bots flier,flier --slots 3 --start-after 0 --id net-t4 --domain $D --seconds 15
H=$LAST
sleep 5
start join.log "$KENKA" join --name latecomer --domain $D
J=$LAST
wait_for $J 40 || fail "the late client failed"
wait_for $H 40 || fail "the host failed"
grep -q "joined: latecomer as player 2" host.log || fail "the host did not admit the late client"
grep -Eq "^ +0.00 s  start" join.log || fail "the late client did not get the start event"
grep -Eq "joined +flier 1" join.log || fail "the late client did not get the earlier events"
grep -q "the match is over" join.log || fail "the late client did not see the end"
echo "ok: a late client got the match and its earlier events"
