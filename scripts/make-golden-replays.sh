#!/usr/bin/env bash
# Records the golden replays that ctest verifies (tests/replays/). Run after a change to the
# physics, with the release build, and commit the files with the change.
set -euo pipefail
cd "$(dirname "$0")/.."
kenka=build/release/kenka
[ -x "$kenka" ] || { echo "make-golden-replays: build first (scripts/test.sh release)" >&2; exit 1; }
mkdir -p tests/replays
"$kenka" match --arena pocket --bots fighter,flier --line 25 --seconds 12 --seed 1 \
  --record tests/replays/pocket-fighter-flier.kenkarpl > /dev/null
"$kenka" match --arena pocket --bots chaos,chaos,flier --line 20 --seconds 6 --seed 7 \
  --record tests/replays/pocket-chaos.kenkarpl > /dev/null
ls -l tests/replays
