#!/usr/bin/env bash
# Installs what kenka needs (if missing), builds the release program, and flies the default
# kite: the paper's rectangle on 30 m of line in a 6 m/s wind. Extra arguments go to
# `kenka fly` (see build/release/kenka fly --help).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target kenka >/dev/null
exec build/release/kenka fly "$@"
