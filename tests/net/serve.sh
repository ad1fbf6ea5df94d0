# kenka serve (issue #36): a server of two matches at once from a rotation, on one participant.
# Players find them with kenka list, bots take the one that plays soonest with --any, a third
# player finds one full and is told of the other, the one that ends is followed by the next,
# /metrics, /healthz and /readyz answer, and SIGTERM drains it: the lobby closes, the running
# match plays on to its end, its replay and result are written, and the server exits 0.
TEST=serve; D=27
source "$(dirname "$0")/common.sh"
rm -rf replays state data
cat > rotation.txt <<'ROT'
# the duel fills with the players who come; the casual match's free slots go to bots after 25 s (after the third player has asked)
[duel]
label duel
slots 2
fill flier after 60
seconds 6
[casual]
label casual
arena riverbank
slots 3
fill flier,fighter after 25
seconds 10
ROT
start serve.log "$KENKA" serve --matches 2 --rotation rotation.txt --domain $D --replays replays --keep-replays 10 \
  --results results.sqlite --metrics 127.0.0.1:0 --json
S=$LAST
export XDG_STATE_HOME="$PWD/state" XDG_DATA_HOME="$PWD/data"
wait_until 20 "the server did not announce two matches" grep -q '"event":"announced".*"match":"casual-' serve.log
wait_until 20 "the server did not announce the duel" grep -q '"event":"announced".*"match":"duel-' serve.log
duel=$(py '[l["match"] for l in lines if l.get("event") == "announced" and l["match"].startswith("duel-")][0]' serve.log)
casual=$(py '[l["match"] for l in lines if l.get("event") == "announced" and l["match"].startswith("casual-")][0]' serve.log)
port=$(py '[l["address"] for l in lines if l.get("event") == "metrics"][0].split(":")[1]' serve.log)
# kenka list sees both, with their labels, arenas and free slots, and the host's name.
"$KENKA" list --domain $D --json --wait 2 > list.json 2> list.err || fail "kenka list failed"
python3 - "$duel" "$casual" <<'PY' || fail "kenka list did not show the two matches as announced"
import json, sys
rows = {r["match"]: r for r in json.load(open("list.json"))}
d, c = rows[sys.argv[1]], rows[sys.argv[2]]
assert d["label"] == "duel" and d["arena"] == "meadow" and d["phase"] == "lobby" and d["slots"] == 2, d
assert d["free_slots"] == 2 and d["time_left_s"] > 50, d
assert c["label"] == "casual" and c["arena"] == "riverbank" and c["slots"] == 3, c
assert d["host"] and d["participant"] == c["participant"], (d, c)  # one participant serves both
assert d["age_s"] < 2.5, d
PY
"$KENKA" list --domain $D --label duel --wait 1 > list.txt 2>&1 || fail "kenka list --label failed"
grep -q "$duel" list.txt && ! grep -q "$casual" list.txt || fail "kenka list --label duel showed other matches"
# Two bots ask for any duel: both get the same one, which starts when it is full.
start b1.log "$KENKA" bot --any --label duel --domain $D --name b1 --json
B1=$LAST
start b2.log "$KENKA" bot --any --label duel --domain $D --name b2 --json
B2=$LAST
wait_until 20 "the duel did not start with both bots" grep -q "\"event\":\"started\".*\"match\":\"$duel\"" serve.log
grep -q "\"event\":\"joined\",\"player\":[01],\"name\":\"b1\".*\"match\":\"$duel\"" serve.log || fail "b1 did not join the duel"
# A third finds it full and is told of the casual match, which has room.
"$KENKA" bot --match "$duel" --domain $D --name b3 > b3.log 2> b3.err && fail "a third player got into a full duel"
grep -q "the match is full (2 slots).*try match $casual (casual, riverbank" b3.err || fail "the full refusal named no other match"
# The metrics while the duel runs.
curl_py() { python3 - "$@" <<'PY'
import sys, urllib.request, urllib.error
try:
    r = urllib.request.urlopen("http://127.0.0.1:%s%s" % (sys.argv[1], sys.argv[2]), timeout=5)
    print(r.status); print(r.read().decode())
except urllib.error.HTTPError as e:
    print(e.code); print(e.read().decode())
PY
}
sleep 1.5  # a second of ticks behind the figures
curl_py $port /metrics > metrics.txt
head -n 1 metrics.txt | grep -qx 200 || fail "/metrics did not answer 200"
grep -q "^kenka_matches_running 1$" metrics.txt || fail "/metrics: not one match running"
grep -q "^kenka_players{match=\"$duel\",label=\"duel\"} 2$" metrics.txt || fail "/metrics: the duel's two players"
grep -q "^kenka_ticks_total{match=\"$duel\",label=\"duel\"} [1-9]" metrics.txt || fail "/metrics: the duel's ticks"
grep -q "^kenka_tick_period_seconds{match=\"$duel\",label=\"duel\",quantile=\"0.5\"} 0.008[2-4]" metrics.txt \
  || fail "/metrics: the duel's median tick period is not 8.3 ms (120 Hz)"
grep -q "^kenka_inputs_refused_total{match=\"$duel\",label=\"duel\",reason=\"bad_mac\"} 0$" metrics.txt \
  || fail "/metrics: refusals by reason"
[ "$(curl_py $port /healthz | head -n 1)" = 200 ] || fail "/healthz is not live"
[ "$(curl_py $port /readyz | head -n 1)" = 200 ] || fail "/readyz is not ready"
[ "$(curl_py $port /other | head -n 1)" = 404 ] || fail "an unknown path was not 404"
wait_for $B1 30 || fail "b1 failed"
wait_for $B2 30 || fail "b2 failed"
# The duel ended: its result is kept, and a new duel takes its place.
wait_until 15 "the duel's result was not written" grep -q "\"event\":\"results\".*\"match\":\"$duel/" serve.log
wait_until 15 "no new duel followed" sh -c "grep '\"event\":\"announced\"' serve.log | grep -v '$duel' | grep -q '\"match\":\"duel-'"
wait_until 40 "the casual match's bots did not start it" grep -q "\"event\":\"started\".*\"match\":\"$casual\"" serve.log
# Drain: the new duel's lobby closes, the casual match plays on to its end, and it exits 0.
kill -TERM $S
sleep 0.5
[ "$(curl_py $port /readyz | head -n 1)" = 503 ] || fail "/readyz still ready while draining"
wait_for $S 60 || fail "the server did not exit 0 after its drain"
grep -q '"event":"draining".*"lobby":true' serve.log || fail "the lobby was not closed by the drain"
grep -q "\"event\":\"draining\",\"lobby\":false,\"match\":\"$casual\"" serve.log || fail "the casual match was not drained"
grep -q "\"event\":\"result\".*\"match\":\"$casual\"" serve.log || fail "the casual match did not play to its end"
grep -q '"event":"done","finished":2,"stopped":1' serve.log || fail "the server's summary"
# Every replay is whole and verifies; the store has both matches, with the bots' ratings.
[ "$(ls replays/*.kenkarpl | wc -l)" = 2 ] || fail "not two replays in replays/"
ls replays/*.part 2>/dev/null && fail "a replay was left unfinished"
for r in replays/*.kenkarpl; do "$KENKA" replay verify "$r" > verify.log 2>&1 || fail "$r does not verify"; done
"$KENKA" results --results results.sqlite --json > results.json || fail "kenka results failed"
python3 - "$duel" "$casual" <<'PY' || fail "the results store does not hold both matches"
import json, sys
rows = {r["match_id"].split("/")[0]: r for r in json.load(open("results.json"))}
assert sorted(rows) == sorted(sys.argv[1:]), rows.keys()
assert rows[sys.argv[1]]["label"] == "duel" and rows[sys.argv[2]]["label"] == "casual", rows
assert sorted(p["name"] for p in rows[sys.argv[1]]["players"]) == ["b1", "b2"], rows[sys.argv[1]]
assert all(r["replay"].endswith(".kenkarpl") for r in rows.values()), rows
PY
echo "ok: two matches at once, found by list, joined by --any, the full one naming the other, metrics, and a drain"
