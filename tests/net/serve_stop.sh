# kenka serve's second signal (issue #36): SIGTERM drains, a second SIGTERM stops the running
# match at once; the replay is still closed whole (it verifies), the stopped match keeps no
# result, and the server exits 0.
TEST=serve_stop; D=28
source "$(dirname "$0")/common.sh"
rm -rf replays state data
export XDG_STATE_HOME="$PWD/state" XDG_DATA_HOME="$PWD/data"
cat > rotation.txt <<'ROT'
[long]
slots 2
fill flier,fighter after 0
seconds 600
ROT
start serve.log "$KENKA" serve --matches 1 --rotation rotation.txt --domain $D --replays replays --results default
S=$LAST
wait_until 20 "the match did not start" grep -q "started: 2 players" serve.log
sleep 2
kill -TERM $S
wait_until 5 "the first signal did not drain" grep -q "the match plays on to its end" serve.log
kill -0 $S 2>/dev/null || fail "the server went at the first signal, with a 600 s match running"
kill -TERM $S
t0=$(date +%s.%N)
wait_for $S 10 || fail "the server did not exit 0 after the second signal"
awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN {exit !(b - a < 5)}' || fail "the second signal took more than 5 s"
grep -q "stopping now (a second signal)" serve.log || fail "the second signal was not said"
grep -q "closed after" serve.log || fail "the match was not closed"
grep -q "done: 0 matches played to the end, 1 stopped" serve.log || fail "the summary"
[ "$(ls replays/*.kenkarpl | wc -l)" = 1 ] || fail "the stopped match's replay is not in replays/"
"$KENKA" replay verify replays/*.kenkarpl > verify.log 2>&1 || fail "the stopped match's replay does not verify"
grep -q "results: match" serve.log && fail "a stopped match kept a result"
echo "ok: the second signal stopped the match at once, its replay closed whole"
