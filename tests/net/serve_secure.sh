# kenka serve in the secure mode (issues #33 and #36): two matches on one secure participant,
# two players with certificates of the match authority find them with kenka list and take one
# with --any; a client without a certificate sees none of them.
TEST=serve_secure; D=29
source "$(dirname "$0")/common.sh"
rm -rf ca state data
export XDG_STATE_HOME="$PWD/state" XDG_DATA_HOME="$PWD/data"
"$KENKA" certs init ca > certs.log 2>&1 || fail "certs init failed"
for who in "box host" "bob player" "amy player"; do
  set -- $who
  "$KENKA" certs issue ca $1 --role $2 >> certs.log 2>&1 || fail "certs issue $1 failed"
done
printf '[duel]\nlabel duel\nslots 2\nseconds 4\n' > rotation.txt
start serve.log "$KENKA" serve --secure ca/box --matches 2 --rotation rotation.txt --domain $D
S=$LAST
wait_until 20 "the secure server did not announce two matches" sh -c '[ "$(grep -c "announced: .*secure mode" serve.log)" -ge 2 ]'
"$KENKA" list --secure ca/bob --domain $D --wait 2 --json > list.json 2> list.err || fail "kenka list --secure failed"
python3 -c "import json; assert len(json.load(open('list.json'))) == 2" || fail "the secure list did not show both matches"
"$KENKA" list --domain $D --wait 2 --json > open-list.json 2> open-list.err || fail "kenka list without --secure failed"
python3 -c "import json; assert json.load(open('open-list.json')) == []" || fail "a client without a certificate saw the matches"
start bob.json "$KENKA" bot --secure ca/bob --any --domain $D --name bob --json
B=$LAST
sleep 1
"$KENKA" bot --secure ca/amy --any --domain $D --name amy --json > amy.json 2> amy.err || fail "amy failed"
wait_for $B 20 || fail "bob failed"
[ "$(py 'last["match"]' bob.json)" = "$(py 'last["match"]' amy.json)" ] || fail "--any put the two players in different matches"
grep -q "started: 2 players" serve.log || fail "their match did not start"
kill -TERM $S
wait_for $S 30 || fail "the secure server did not drain to exit 0"
echo "ok: a secure server's matches, listed and joined with certificates only"
