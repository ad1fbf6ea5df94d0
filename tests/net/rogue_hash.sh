# A stranger on the domain changes nothing (issue #33): the same bots-only match with a fixed
# seed, once alone and once with the rogue stranger writing 200 input instances, fakes and a join
# flood all through it, ends in the same state hash; the host counts what it kept out.
TEST=rogue_hash; D=19
source "$(dirname "$0")/common.sh"
run_host() {
  "$KENKA" host --bots flier,fighter --slots 2 --id net-t19 --domain $D --seconds 8 --seed 3 --json > "$1" 2> "$1.err"
}
run_host alone.jsonl || fail "the host alone failed"
start attacked.jsonl "$KENKA" host --bots flier,fighter --slots 2 --id net-t19 --domain $D --seconds 8 --seed 3 --json
H=$LAST
start stranger.json "$KENKA_ROGUE" $D 0 stranger 6
S=$LAST
wait_for $H 60 || fail "the attacked host failed"
wait_for $S 30 || fail "the stranger failed"
a=$(py "last['state_hash']" alone.jsonl); b=$(py "last['state_hash']" attacked.jsonl)
[ -n "$a" ] && [ "$a" = "$b" ] || fail "the state hash differs with the stranger: $a alone, $b attacked"
check "last['inputs']['filtered'] > 10000 and last['inputs']['accepted'] == 0" attacked.jsonl "the stranger's inputs never reached the host's reader"
check "last['joins']['refused'] + last['joins']['flood'] > 1000 and last['joins']['accepted'] == 0" attacked.jsonl "its join flood was refused (the match is full) or cut"
check "last['inputs']['filtered'] == 0" alone.jsonl "nothing was filtered alone"
echo "ok: the match ended in the same state ($a) with the stranger on the domain"
