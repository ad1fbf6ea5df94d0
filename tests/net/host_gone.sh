# A host killed with SIGKILL (issue #33): every client notices within 5 s (its DDS lease is
# 2 s in assets/dds/loopback.xml), says why and exits non-zero (3): a bot, a person's client
# and a spectator.
TEST=host_gone; D=21
source "$(dirname "$0")/common.sh"
export XDG_STATE_HOME="$PWD/state"
start host.jsonl "$KENKA" host --slots 2 --id net-t21 --domain $D --seconds 120 --json
H=$LAST
start bot.log "$KENKA" bot --kind flier --name steady --domain $D; B=$LAST
start join.log "$KENKA" join --name alice --domain $D --no-view --device sim; J=$LAST
wait_until 30 "the match did not start" grep -q '"started"' host.jsonl
start spectate.log kenka_render spectate --domain $D --http 127.0.0.1:0 --size 320x180 --fps 5; W=$LAST
wait_until 30 "the spectator did not start" grep -q "watching match" spectate.log
sleep 2
kill -9 $H
killed=$(date +%s.%N)
for p in $B $J $W; do
  wait_for $p 15; rc=$?
  [ $rc -eq 3 ] || fail "client $p exited $rc after the host was killed, not 3"
done
took=$(python3 -c "import time; print(round(time.time() - $killed, 1))")
python3 -c "import sys; sys.exit(0 if $took <= 5.5 else 1)" || fail "the clients took $took s to go"
for f in bot.log.err join.log.err spectate.log.err; do
  grep -q "the host is gone" $f || fail "$f does not say the host is gone"
done
echo "ok: all three clients saw the host gone and exited 3 within $took s"
