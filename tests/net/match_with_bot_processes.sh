# Host plus three `kenka bot` processes play a 60 s match to its end (the clock's, or the
# rules' when kites are down sooner); each bot got its world within the bandwidth budget; the
# replay it wrote verifies (issue #5).
TEST=match_with_bot_processes; D=11
source "$(dirname "$0")/common.sh"
start host.jsonl "$KENKA" host --slots 3 --id net-t1 --domain $D --seconds 60 --manja 0 --record m.kenkarpl --json
H=$LAST
BOTS=()
for k in fighter flier chaos; do start bot-$k.json "$KENKA" bot --kind $k --domain $D --json; BOTS+=($LAST); done
wait_for $H 150 || fail "the host failed"
for b in "${BOTS[@]}"; do wait_for $b 20 || fail "a bot failed"; done
check "sum(1 for l in lines if l['event'] == 'joined') == 3" host.jsonl "three bots joined"
check "not any(l['event'] == 'left' for l in lines)" host.jsonl "nobody left"
check "last['event'] == 'result' and last['seconds'] <= 60 and any(l['event'] == 'end' for l in lines)" host.jsonl "the match ran to its end"
check "last['inputs']['accepted'] > 3 * 100 * last['seconds'] and sum(v for k, v in last['inputs'].items() if k != 'accepted') == 0" host.jsonl "every bot's inputs counted, none rejected"
for k in fighter flier chaos; do
  check "last['why_over'] == 'the match is over' and last['snapshots'] > 40 * last['seconds'] and last['rejected_snapshots'] == 0" bot-$k.json "the $k bot saw the match to its end"
done
# Each client's snapshots and haptic feed within the host's default budget (256 kbit/s).
for k in fighter flier chaos; do
  check "0 < 8 * (last['snapshot_bytes_per_s'] + last['haptic_bytes_per_s']) <= 256000" bot-$k.json "the $k bot got its world within 256 kbit/s"
done
"$KENKA" replay verify m.kenkarpl > verify.log 2>&1 || fail "the replay does not verify"
grep -q "verified: $(py "last['ticks']" host.jsonl) ticks replayed" verify.log || fail "the replay is not the whole match"
echo "ok: 60 s match with three bot processes; replay verified"
