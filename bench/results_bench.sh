#!/usr/bin/env bash
# Results writes a second into SQLite and into PostgreSQL (issue #36), each against the spool's
# own writes in the same run (bench/results_bench.cpp). PostgreSQL: Debian's server, started here
# in a folder of its own (as `nobody` when run as root), on a loopback port, with its defaults
# (fsync on, synchronous_commit on: every transaction on disk before it is acknowledged).
# usage: bench/results_bench.sh [N]   (after scripts/test.sh built it; default 500 matches)
set -eu
N=${1:-500}
B=${KENKA_BENCH:-build/release/bench/kenka_results_bench}
W=$(mktemp -d)
"$B" "$W/results.sqlite" "$N"
PGBIN=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)
[ -x "$PGBIN/initdb" ] || { echo "PostgreSQL's server is not installed: no PostgreSQL figure"; exit 0; }
AS=(); if [ "$(id -u)" = 0 ]; then chown nobody "$W"; AS=(runuser -u nobody --); fi
PORT=$((40000 + $$ % 20000))
"${AS[@]}" "$PGBIN/initdb" -D "$W/pg" -A trust -U kenka > "$W/initdb.log"
"${AS[@]}" "$PGBIN/pg_ctl" -D "$W/pg" -l "$W/pg.log" -w -o "-p $PORT -k $W -c listen_addresses=127.0.0.1" start > /dev/null
trap '"${AS[@]}" "$PGBIN/pg_ctl" -D "$W/pg" stop -m immediate > /dev/null 2>&1' EXIT
"$PGBIN/createdb" -h 127.0.0.1 -p $PORT -U kenka bench
"$B" "postgresql://kenka@127.0.0.1:$PORT/bench" "$N"
