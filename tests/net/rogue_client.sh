# A rogue client (issues #5 and #33), in both its modes at once. As a player: another player's
# id under its own session key, a participant that never joined, a guessed MAC, a valid sample
# sent again, NaN, out of range, stale and future ticks, a 10 kHz flood, and rejoins of the
# victim's slot. As a stranger that never joined: 200 input instances, a fake announcement,
# fake snapshots, events and a fake 500 N haptic feed under the real match id, and a join
# flood. None of it applies (the victim's line is not reeled out), the victim plays to the end
# and drops every fake, its force loop never gets a fake feed, the host's tick rate holds, and
# the counters show every kind of reject.
TEST=rogue_client; D=13
source "$(dirname "$0")/common.sh"
start host.jsonl "$KENKA" host --slots 2 --id net-t3 --domain $D --seconds 25 --json
H=$LAST
start victim.json "$KENKA" bot --kind flier --name victim --domain $D --device sim --json
V=$LAST
wait_until 30 "the victim's bot did not join" grep -q '"joined"' host.jsonl
start rogue.json "$KENKA_ROGUE" $D 0 player
R=$LAST
wait_until 30 "the match did not start" grep -q '"started"' host.jsonl
start stranger.json "$KENKA_ROGUE" $D 0 stranger 6
S=$LAST
wait_for $R 60 || fail "the rogue client failed"
wait_for $S 60 || fail "the stranger failed"
wait_for $H 60 || fail "the host failed"
wait_for $V 20 || fail "the victim's bot failed"
check "last['why_over'] == 'the match is over'" victim.json "the victim played on to the end"
c="last['inputs']"
check "$c['wrong_participant'] > 100 and $c['bad_mac'] > 100 and $c['replayed'] > 100" host.jsonl "spoofed, guessed-MAC and replayed inputs rejected and counted"
check "$c['not_finite'] > 100 and $c['out_of_range'] > 100" host.jsonl "NaN and out-of-range inputs rejected and counted"
check "$c['stale'] > 100 and $c['future'] > 100 and $c['flood'] > 10000" host.jsonl "stale, future and flood inputs rejected and counted"
check "$c['filtered'] > 10000" host.jsonl "the stranger's inputs for ids the match has no player for never reached the host's reader"
j="last['joins']"
check "$j['flood'] > 1000 and $j['bad_proof'] >= 1 and $j['refused'] >= 2 and $j['takeovers'] == 0" host.jsonl "the join flood was cut, the rejoins of the victim's slot refused"
check "$j['accepted'] == 2" host.jsonl "only the victim and the rogue joined"
check "abs(last['tick_period_mean_ms'] - 1000 / 120) < 0.25" host.jsonl "the tick rate held (8.33 ms a tick)"
check "abs(last['victim_line_after_m'] - last['victim_line_before_m']) < 0.2" rogue.json "the victim's line was not reeled by the rogue"
check "sum(1 for l in lines if l['event'] == 'ignored') < 30" host.jsonl "each kind of bad input is logged once per source"
d="last['dropped']"
check "$d['foreign'] > 100 and $d['feeds'] > 100 and $d['rival_announcements'] > 100" victim.json "the victim dropped the fake snapshots, events, feeds and announcements"
check "last['force_loop']['max_force_n'] < 2.0" victim.json "the fake 500 N feed never reached the force loop"
echo "ok: the rogue's and the stranger's inputs and fakes were all refused; the tick held"
