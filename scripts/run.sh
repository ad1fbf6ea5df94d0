#!/usr/bin/env bash
# Installs what kenka needs (if missing), builds the release program, and plays the default
# headless match: a fighter and a flier on the meadow, three minutes at most, printing its
# events and result and writing its replay to match.kenkarpl (check it with
# `build/release/kenka replay verify match.kenkarpl`); then renders the replay off-screen to
# match.mp4 (640x360, 30 fps, the spectator's orbit). Extra arguments go to `kenka match`
# (see build/release/kenka match --help).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target kenka >/dev/null
build/release/kenka match --record match.kenkarpl "$@"
exec build/release/kenka replay render match.kenkarpl --out match.mp4 --size 640x360
