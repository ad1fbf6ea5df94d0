# A rogue client (spoofed player id, a participant that never joined, wrong token, NaN, out of
# range, stale and future ticks, a 10 kHz flood): none of its bad inputs apply (the victim's
# line is not reeled out), the host's tick rate holds, the counters show the rejects (issue #5).
TEST=rogue_client; D=13
source "$(dirname "$0")/common.sh"
start host.jsonl "$KENKA" host --slots 2 --id net-t3 --domain $D --seconds 20 --json
H=$LAST
start victim.json "$KENKA" bot --kind flier --name victim --domain $D --json
V=$LAST
wait_until 30 "the victim's bot did not join" grep -q '"joined"' host.jsonl
start rogue.json "$KENKA_ROGUE" $D 0
R=$LAST
wait_for $R 60 || fail "the rogue client failed"
wait_for $H 60 || fail "the host failed"
wait_for $V 20 || fail "the victim's bot failed"
check "last['why_over'] == 'the match is over'" victim.json "the victim played on to the end"
c="last['inputs']"
check "$c['wrong_participant'] > 100 and $c['unknown_player'] == 0 and $c['bad_token'] > 100 and $c['not_finite'] > 100 and $c['out_of_range'] > 100" host.jsonl "spoofed, wrong-token, NaN and out-of-range inputs rejected and counted"
check "$c['stale'] > 100 and $c['future'] > 100 and $c['flood'] > 10000" host.jsonl "stale, future and flood inputs rejected and counted"
check "abs(last['tick_period_mean_ms'] - 1000 / 120) < 0.25" host.jsonl "the tick rate held (8.33 ms a tick)"
check "abs(last['victim_line_after_m'] - last['victim_line_before_m']) < 0.2" rogue.json "the victim's line was not reeled by the rogue"
check "sum(1 for l in lines if l['event'] == 'ignored') < 20" host.jsonl "each kind of bad input is logged once per source"
echo "ok: the rogue's inputs were all refused; the tick held"
