#!/usr/bin/env bash
# Installs what kenka needs (if missing), builds the release program, and plays the default
# headless match: a fighter and a flier on the meadow, three minutes at most, printing its
# events and result and writing its replay to match.kenkarpl (check it with
# `build/release/kenka replay verify match.kenkarpl`). Extra arguments go to `kenka match`
# (see build/release/kenka match --help).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target kenka >/dev/null
exec build/release/kenka match --record match.kenkarpl "$@"
