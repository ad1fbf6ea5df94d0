# The results store on a real PostgreSQL (issue #36): Debian's `postgresql`, started here in a
# folder of its own, as a user that is not root (PostgreSQL refuses to run as root), on a
# loopback port. First the store's own tests (kenka_postgres_tests), then a server whose
# database is stopped in the middle of a match and started again: the match plays on, its
# result waits in the spool, and is written once the database is back, exactly once.
# Skips (77) only where PostgreSQL's programs are not installed, and says so.
set -u
: "${KENKA:?}" "${PG_TESTS:?}" "${WORK:?}"
PGBIN=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)
if [ -z "$PGBIN" ] || [ ! -x "$PGBIN/initdb" ]; then
  echo "SKIP: PostgreSQL's server is not installed (Debian's postgresql package; scripts/install-deps.sh installs it)"
  exit 77
fi
DIR="$WORK/postgres"
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR" || exit 1
# As root, the server runs as `nobody`, in a folder it owns.
AS=()
if [ "$(id -u)" = 0 ]; then
  chown nobody "$DIR"
  AS=(runuser -u nobody --)
fi
PORT=$((20000 + $$ % 20000))
fail() {
  echo "FAIL: $*" >&2
  for f in pg.log serve.log serve.log.err; do [ -s "$f" ] && { echo "--- $f" >&2; tail -n 25 "$f" >&2; }; done
  exit 1
}
pg() { "${AS[@]}" "$PGBIN/pg_ctl" -D "$DIR/data" -l "$DIR/pg.log" "$@"; }
SERVE=""
cleanup() {
  [ -n "$SERVE" ] && kill -9 "$SERVE" 2>/dev/null
  pg stop -m immediate > /dev/null 2>&1
}
trap cleanup EXIT
"${AS[@]}" "$PGBIN/initdb" -D "$DIR/data" -A trust -U kenka > initdb.log 2>&1 || { cat initdb.log; fail "initdb"; }
start_pg() {
  pg -w -o "-p $PORT -k $DIR -c listen_addresses=127.0.0.1" start > /dev/null || fail "pg_ctl start"
}
start_pg
"$PGBIN/createdb" -h 127.0.0.1 -p $PORT -U kenka kenka_test || fail "createdb"
export KENKA_TEST_PG_URL="postgresql://kenka@127.0.0.1:$PORT/kenka_test"
"$PG_TESTS" || fail "the store's tests on PostgreSQL"

# A server whose database goes away in the middle of a match and comes back.
"$PGBIN/createdb" -h 127.0.0.1 -p $PORT -U kenka kenka_serve || fail "createdb"
URL="postgresql://kenka@127.0.0.1:$PORT/kenka_serve"
export XDG_STATE_HOME="$DIR/state" XDG_DATA_HOME="$DIR/data-home"
cat > rotation.txt <<'ROT'
[quick]
slots 2
fill flier,fighter after 0
seconds 6
ROT
"$KENKA" serve --matches 1 --rotation rotation.txt --domain 230 --results "$URL" --json > serve.log 2> serve.log.err &
SERVE=$!
until grep -q '"event":"started"' serve.log; do sleep 0.2; kill -0 $SERVE 2>/dev/null || fail "the server died"; done
sleep 2
pg stop -m fast > /dev/null || fail "pg_ctl stop"
# The match plays on; its result waits.
for _ in $(seq 1 60); do grep -q '"event":"results".*"waiting":1' serve.log && break; sleep 0.25; done
grep -q '"event":"results".*"waiting":1' serve.log || fail "the result did not wait in the spool with the database down"
first=$(python3 -c "import json;print([json.loads(l)['match'] for l in open('serve.log') if '\"event\":\"result\"' in l][0])")
start_pg
# Delivered when the next match ends (or the server's retry, whichever is first), once.
for _ in $(seq 1 120); do grep -q "\"event\":\"results\".*\"written\":2" serve.log && break; sleep 0.25; done
grep -q '"event":"results".*"written":2' serve.log || fail "the waiting result was not written when the database came back"
kill -TERM $SERVE
for _ in $(seq 1 60); do kill -0 $SERVE 2>/dev/null || break; sleep 0.25; done
wait $SERVE || fail "the server did not exit 0"
SERVE=""
n=$("$PGBIN/psql" -h 127.0.0.1 -p $PORT -U kenka -d kenka_serve -tAc "SELECT count(*) FROM matches WHERE match_id LIKE '$first/%'")
[ "$n" = 1 ] || fail "the match that waited is in the store $n times, not once"
total=$("$PGBIN/psql" -h 127.0.0.1 -p $PORT -U kenka -d kenka_serve -tAc "SELECT count(*) FROM matches")
[ "$total" -ge 2 ] || fail "the store has $total matches, not the two played"
[ -z "$(ls "$XDG_STATE_HOME/kenka/results-spool/" 2>/dev/null | grep -v '^\.')" ] || fail "the spool is not empty"
"$KENKA" ratings --results "$URL" --json > ratings.json || fail "kenka ratings on PostgreSQL"
python3 -c "import json;r=json.load(open('ratings.json'));assert {x['player'] for x in r} == {'bot:flier','bot:fighter'}, r" \
  || fail "the bots' ratings"
echo "ok: PostgreSQL's store tests, and a database stopped mid-match lost nothing and wrote it once"
