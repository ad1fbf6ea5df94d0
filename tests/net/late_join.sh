# Late join: a client joining after the start (checked, from the host's log and the client's)
# gets the match and its events (the start, who joined before it) from the transient-local
# event topic (issue #5).
TEST=late_join; D=14
source "$(dirname "$0")/common.sh"
start host.log "$KENKA" host --bots flier,flier --slots 3 --start-after 0 --id net-t4 --domain $D --seconds 15
H=$LAST
sleep 5
start join.log kenka_render join --name latecomer --domain $D
J=$LAST
wait_for $J 40 || fail "the late client failed"
wait_for $H 40 || fail "the host failed"
grep -q "joined: latecomer as player 2" host.log || fail "the host did not admit the late client"
# It joined after the start: the host logged the start before admitting it, and the client's
# own join event is at a match time past the start (it was started 5 s after the host).
start_at=$(grep -nE "^ +[0-9.]+ s  start$" host.log | head -n 1 | cut -d: -f1)
admitted_at=$(grep -n "joined: latecomer as player 2" host.log | head -n 1 | cut -d: -f1)
[ -n "$start_at" ] && [ "$admitted_at" -gt "$start_at" ] || fail "the host admitted the client before the match started"
joined_s=$(awk '$2 == "s" && $3 == "joined" && $4 == "latecomer" {print $1; exit}' join.log)
[ -n "$joined_s" ] || fail "the late client did not get its own join event"
awk -v t="$joined_s" 'BEGIN {exit !(t >= 1.0)}' || fail "the client joined at $joined_s s of the match, not after its start"
grep -Eq "^ +0.00 s  start" join.log || fail "the late client did not get the start event"
grep -Eq "joined +flier 1" join.log || fail "the late client did not get the earlier events"
grep -q "the match is over" join.log || fail "the late client did not see the end"
echo "ok: a late client got the match and its earlier events"
