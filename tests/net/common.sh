# Shared by the network tests: each runs real kenka processes on its own DDS domain over
# loopback, in its own folder under $WORK, and kills what it started on the way out.
set -u
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill -9 "$p" 2>/dev/null; done; }
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in *.log *.jsonl *.json *.err; do [ -s "$f" ] && { echo "--- $f" >&2; tail -n 15 "$f" >&2; }; done
  exit 1
}
# start OUT CMD...: runs CMD in the background, stdout to OUT, stderr to OUT.err; $LAST is its pid.
start() { local out=$1; shift; "$@" > "$out" 2> "$out.err" & LAST=$!; PIDS+=($LAST); }
# wait_for PID SECONDS: waits for the process and returns its exit status; fails past the limit.
wait_for() {
  local pid=$1 limit=$2 t=0
  while kill -0 "$pid" 2>/dev/null; do
    sleep 0.5; t=$((t + 1))
    [ $t -gt $((limit * 2)) ] && fail "process $pid still running after $limit s"
  done
  wait "$pid"
}
# wait_until SECONDS WHAT CMD...: runs CMD every 0.25 s until it succeeds; fails with WHAT past
# the limit (a wait that gave up silently would let the test go on without what it waited for).
wait_until() {
  local limit=$1 what=$2 t=0
  shift 2
  until "$@"; do
    sleep 0.25; t=$((t + 1))
    [ $t -gt $((limit * 4)) ] && fail "$what (waited $limit s)"
  done
}
# py EXPR FILE: evaluates EXPR with `lines` the JSON objects of FILE (one a line) and `last`
# the last of them; prints the value.
py() { python3 -c "import json,sys
lines=[json.loads(l) for l in open(sys.argv[2]) if l.strip().startswith('{')]
last=lines[-1] if lines else {}
print($1)" "$1" "$2"; }
# check EXPR FILE WHAT: fails with WHAT unless EXPR holds.
check() { [ "$(py "$1" "$2")" = "True" ] || fail "$3 ($1 on $2)"; }
# kenka_render ARGS...: `$KENKA ARGS` for a process that draws (join with its view, spectate).
# Mesa keeps allocations to the end of the process and unloads its driver before an ASan
# build's LeakSanitizer looks, which then finds them in an unknown module: not ours to check
# for leaks (the cli tests' renders do the same). Everything else in it is still checked.
kenka_render() { ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" "$KENKA" "$@"; }
# need_python_peer: Python's `cyclonedds` (PyPI, its own libddsc) in a virtual environment at
# $VENV, installed the first time; a test that needs it skips (exit 77) where it cannot be.
need_python_peer() {
  VENV="$WORK/pyvenv"
  if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c "import cyclonedds" 2>/dev/null; then
    if ! { python3 -m venv "$VENV" && "$VENV/bin/pip" install -q "cyclonedds==11.0.1"; } > pip.log 2>&1; then
      echo "SKIP: the cyclonedds package from PyPI cannot be installed here (see $WORK/$TEST/pip.log)"
      exit 77
    fi
  fi
}
mkdir -p "$WORK/$TEST" && cd "$WORK/$TEST" && rm -f ./*
