#!/usr/bin/env bash
# The fuzz corpus through the command line (issue #34): every seed and every regression file of
# tests/fuzz/corpus/ given to the commands that read its kind, as a user would give it. Each run
# must end on its own, within 30 s and 2 GB, with a status kenka documents: 0 (ran), 1 (a
# divergence or an engine error), 3 (verify: not verified), or 2 with a one-line error; never a
# signal, a sanitizer's report or a second line.
# Usage: corpus_cli.sh KENKA CORPUS_DIR WORK_DIR
set -u
kenka=$1 corpus=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
runs=0 bad=0
# Under ASan the address space is the sanitizer's (terabytes reserved): its own RSS limit holds
# the memory there, ulimit -v everywhere else.
asan=0
if nm -C "$kenka" 2>/dev/null | grep -q __asan_init; then asan=1; fi
export ASAN_OPTIONS="${ASAN_OPTIONS:-}:hard_rss_limit_mb=2048:detect_leaks=0"
run() {
  local what=$1
  shift
  runs=$((runs + 1))
  local rc
  if [ $asan = 1 ]; then
    timeout 30 "$kenka" "$@" > out.txt 2> err.txt
    rc=$?
  else
    (ulimit -v $((2 * 1024 * 1024)) && exec timeout 30 "$kenka" "$@") > out.txt 2> err.txt
    rc=$?
  fi
  local why=""
  case $rc in
    0 | 1 | 3) ;;
    2) [ "$(grep -c '' err.txt)" -le 1 ] || why="exit 2 with more than one line on stderr" ;;
    124) why="still running after 30 s" ;;
    *) why="exit $rc" ;;
  esac
  if grep -q "Sanitizer\|runtime error\|terminate called" err.txt; then why="a sanitizer's report or an abort"; fi
  if [ -n "$why" ]; then
    bad=$((bad + 1))
    echo "FAIL: $what: kenka $*: $why" >&2
    head -n 5 err.txt >&2
  fi
}
shopt -s nullglob
for f in "$corpus"/replay/*; do
  run "replay $(basename "$f")" replay info "$f"
  run "replay $(basename "$f")" replay verify "$f"
  run "replay $(basename "$f")" replay seek "$f" --tick 30 --json
done
for f in "$corpus"/kite/*; do
  run "kite $(basename "$f")" fly --kite "$f" --seconds 0.5 --json
done
for f in "$corpus"/arena/*; do
  run "arena $(basename "$f")" fly --arena "$f" --spinup 0 --seconds 0.2 --json
done
# A terrain image is read through an arena that names it, beside it in the work folder.
for f in "$corpus"/pgm/*; do
  cp "$f" terrain.pgm
  printf 'name t\nsize 100 100 60\ncell 5\nspawn 10 10 20 20\nterrain terrain.pgm 20\n' > terrain.arena
  run "pgm $(basename "$f")" fly --arena terrain.arena --spinup 0 --seconds 0.2 --json
done
for f in "$corpus"/picture/*; do
  rm -f drawn.kite drawn.png
  run "picture $(basename "$f")" kite from-image "$f" --out drawn.kite
done
echo "corpus through the CLI: $runs runs, $bad failed"
[ $runs -gt 0 ] && [ $bad -eq 0 ]
