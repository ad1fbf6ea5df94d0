# The secure mode (issue #33): DDS Security with a match authority made by `kenka certs`. A host,
# a bot, a person's client and a spectator, each with its certificate from the authority, play
# and watch a match. Participants that try without a certificate, with one from another
# authority, or with an expired one cannot even discover the match, and neither can the Python
# peer whose mistyped reader crashed the host of the default mode before. The host lives.
TEST=secure_match; D=24
source "$(dirname "$0")/common.sh"
export XDG_STATE_HOME="$PWD/state"
rm -rf ca other-ca state  # a run before this one's authorities: init never overwrites one
"$KENKA" certs init ca > certs.log 2>&1 || fail "certs init failed"
for who in "box host" "alice player" "bob player" "watcher spectator"; do
  set -- $who
  "$KENKA" certs issue ca $1 --role $2 >> certs.log 2>&1 || fail "certs issue $1 failed"
done
"$KENKA" certs init other-ca >> certs.log 2>&1 && "$KENKA" certs issue other-ca mallory --role player >> certs.log 2>&1 || fail "the other authority failed"
"$CERT_TOOL" ca late player expired || fail "the expired identity could not be made"
"$KENKA" certs init ca > again.log 2>&1 && fail "certs init overwrote an authority"
grep -q "not overwritten" again.log || fail "certs init did not say it will not overwrite"
start host.jsonl "$KENKA" host --secure ca/box --slots 2 --id net-t24 --domain $D --seconds 15 --json
H=$LAST
start bob.json "$KENKA" bot --secure ca/bob --kind flier --name bob --domain $D --json; B=$LAST
start alice.json "$KENKA" join --secure ca/alice --name alice --domain $D --no-view --device sim --json; A=$LAST
wait_until 40 "the secure match did not start" grep -q '"started"' host.jsonl
start watch.json kenka_render spectate --secure ca/watcher --domain $D --http 127.0.0.1:0 --size 320x180 --fps 5 --seconds 6 --json
W=$LAST
# Without a certificate, with another authority's, with an expired one: no match to be found.
"$KENKA" bot --domain $D --timeout 4 > none.log 2>&1; rc=$?
[ $rc -eq 1 ] && grep -q "no match announced" none.log || fail "a client without a certificate found the match (exit $rc)"
"$KENKA" bot --secure other-ca/mallory --domain $D --timeout 4 > other.log 2>&1; rc=$?
[ $rc -eq 1 ] && grep -q "no match announced" other.log || fail "a client of another authority found the match (exit $rc)"
"$KENKA" bot --secure ca/late --domain $D --timeout 4 > late.log 2>&1; rc=$?
[ $rc -eq 1 ] || fail "a client with an expired certificate was not refused (exit $rc)"
VENV="$WORK/pyvenv"
if [ -x "$VENV/bin/python" ] && "$VENV/bin/python" -c "import cyclonedds" 2>/dev/null; then
  CYCLONEDDS_URI="file://$KENKA_ASSETS/dds/loopback.xml" timeout 60 "$VENV/bin/python" "$(dirname "$0")/python_rogue.py" "$KENKA_IDL" $D net-t24 > rogue.json 2> rogue.err
  check "not last['announced'] and last['snapshots_read'] == 0" rogue.json "the Python peer without a certificate saw nothing of the match"
else
  echo "note: the Python peer is not installed here; its part of the test is left out"
fi
# A player's certificate of the match's own authority: DDS refuses it every writer of the
# host's topics, and inputs in another player's partition.
"$KENKA_ROGUE" $D 0 secure ca/bob alice > perm.json 2> perm.err || fail "the permissions rogue failed"
check "sorted(last['refused']) == ['announcement', 'event', 'haptic', 'input_as_another', 'join_reply', 'snapshot'] and last['allowed'] == []" perm.json "a player's certificate may write none of the host's topics, nor inputs as another player"
wait_for $W 40 || fail "the spectator failed"
wait_for $A 40 || fail "alice's client failed"
wait_for $B 40 || fail "bob's bot failed"
wait_for $H 40 || fail "the host failed"
check "last['event'] == 'result' and all(p['joined'] and p['connected'] for p in last['players'])" host.jsonl "the secure match ran to its end with both players"
check "last['why_over'] == 'the match is over' and last['dropped']['forged'] == 0" alice.json "alice played to the end"
check "last['why_over'] == 'the match is over'" bob.json "bob played to the end"
check "last['frames'] > 10" watch.json "the spectator drew the match"
echo "ok: the secure match played; strangers, another authority and an expired certificate saw nothing"
