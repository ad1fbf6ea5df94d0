#!/usr/bin/env bash
# Installs what kenka needs (if missing), builds it, and runs every test.
# Usage: scripts/test.sh [preset]     preset: release (default), debug or asan
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
scripts/install-deps.sh
echo "== configure ($preset)"
cmake --preset "$preset" >/dev/null
echo "== build ($preset)"
cmake --build --preset "$preset" -j "$(nproc)"
echo "== test ($preset)"
ctest --preset "$preset" -j "$(nproc)"
