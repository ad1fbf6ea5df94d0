#!/usr/bin/env bash
# The standard match's cost, this working tree against an earlier commit, in one process:
# each build's kenka_core made into a shared object (bench/ab/ab_shim.cpp), both loaded by
# bench/ab/ab_runner.cpp, which steps each one's match a simulated second at a time in turn.
# Separate runs on this shared machine differ by more than the changes they are to compare (the
# same binary 102-188 ms a simulated second at different hours, bench/RESULTS.md); run in turn,
# both see the same moments. Run twice, the builds swapped, so that neither always goes first.
# A change of the physics changes the match (the fight is chaotic), and then the two runs'
# work differs too; the state hashes say whether the matches stayed the same.
# Usage: bench/ab-match.sh BASE_COMMIT [SECONDS] [PLAYERS|flight|wind]     (defaults: 60 s, 8 players)
#   flight: kenka fly's flight (200 segments, BM_FlyOneSimulatedSecond's); wind: the match's wind
#   alone (the meadow's grid, 30 steps a second, one thread)
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: bench/ab-match.sh BASE_COMMIT [SECONDS] [PLAYERS|flight|wind]"
[ $# -ge 1 ] || { echo "$usage" >&2; exit 2; }
base=$(git rev-parse --verify --quiet "$1^{commit}") || { echo "ab-match: no commit '$1'" >&2; exit 2; }
seconds=${2:-60}
players=${3:-8}
[[ "$seconds" =~ ^[0-9]+$ && "$seconds" -ge 1 ]] || { echo "ab-match: SECONDS must be a whole number, 1 or more" >&2; exit 2; }
[[ "$players" == flight || "$players" == wind || ( "$players" =~ ^[0-9]+$ && "$players" -ge 2 && "$players" -le 16 ) ]] ||
  { echo "ab-match: PLAYERS must be 2 to 16, or flight or wind" >&2; exit 2; }
out=build/ab
mkdir -p "$out"
# The core as position-independent code; thread_local kept to the cheap static model (the
# runner's loader is given room for both libraries' blocks below), as in the static build.
core() {  # source dir, build dir
  cmake -S "$1" -B "$2" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_POSITION_INDEPENDENT_CODE=ON \
    -DCMAKE_CXX_FLAGS=-ftls-model=initial-exec >/dev/null
  cmake --build "$2" -j "$(nproc)" --target kenka_core >/dev/null
}
shared() {  # source dir, build dir, output
  g++ -O2 -DNDEBUG -ffp-contract=off -fPIC -ftls-model=initial-exec -std=c++20 -I "$1/core/include" \
    -isystem /usr/include/eigen3 -shared -o "$3" bench/ab/ab_shim.cpp -Wl,-Bsymbolic \
    -Wl,--whole-archive "$2/core/libkenka_core.a" -Wl,--no-whole-archive -lbox2d -lfcl -lccd -lpthread
}
short=$(git rev-parse --short "$base")
if [ ! -d "$out/src-$short" ]; then
  echo "== the sources of $short"
  mkdir -p "$out/src-$short.tmp"
  git archive "$base" | tar -x -C "$out/src-$short.tmp"
  mv "$out/src-$short.tmp" "$out/src-$short"
fi
echo "== building A ($short) and B (this working tree)"
core "$out/src-$short" "$out/core-$short"
core . "$out/core-work"
shared "$out/src-$short" "$out/core-$short" "$out/$short.so"
shared . "$out/core-work" "$out/work.so"
g++ -O2 -std=c++20 -o "$out/ab_runner" bench/ab/ab_runner.cpp -ldl
export GLIBC_TUNABLES=glibc.rtld.optional_static_tls=65536
echo "== $players (players, or the workload), $seconds s: $short against this working tree (work)"
"$out/ab_runner" "$out/$short.so" "$out/work.so" "$seconds" "$players"
echo "== the same, the working tree first"
"$out/ab_runner" "$out/work.so" "$out/$short.so" "$seconds" "$players"
