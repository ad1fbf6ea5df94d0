#!/usr/bin/env bash
# Installs the Debian packages kenka needs. Idempotent: does nothing when all are present.
# Usage: scripts/install-deps.sh        (run as root, or with sudo available)
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config
  libeigen3-dev          # core maths
  libgtest-dev libgmock-dev  # tests
  libbenchmark-dev       # bench/
  libbullet-dev          # bench/: the soft-body rope the line is compared against
  libopencv-dev          # cli/, client/render: PNG pictures, the HUD's text, JPEG and video (FFmpeg)
  libfcl-dev             # core/: collisions between lines, tails and kites
  libbox2d-dev           # core/: the players on the ground
  nlohmann-json3-dev     # cli/, server/: the commands' --json output and the host's log
  cyclonedds-dev cyclonedds-tools  # protocol/, server/, client/: the network (C API, idlc)
  libzstd-dev            # core/: replays' inputs and keyframes compressed (issue #34)
  libsodium-dev          # protocol/: keys, signatures and MACs on the network (issue #33)
  libssl-dev             # cli/: the secure mode's match authority, kenka certs (issue #33)
  libcivetweb-dev        # client/web: HTTP and WebSocket for the browser (spectators, the player's view)
  libsqlite3-dev         # results/: finished matches and ratings, embedded (issue #36)
  libpq-dev              # results/: a PostgreSQL store that many hosts share (issue #36)
  python3 python3-venv   # tests/net: the Python DDS peer (its cyclonedds package comes from PyPI)
  libegl-dev libopengl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri  # client/render: EGL, OpenGL 3.3, llvmpipe
  clang libclang-rt-14-dev  # tests/fuzz: libFuzzer harnesses (issue #34)
)

# Wanted but not needed: the tests that use them skip, saying so, where they cannot be installed.
optional=(
  chromium               # tests/net/spectate.sh: the spectator page in a headless browser
  postgresql             # tests/results/postgres.sh: a real PostgreSQL server for the shared store
)

missing=()
for p in "${packages[@]}" "${optional[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then sudo_cmd=(sudo); else
    echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
required=()
for p in "${missing[@]}"; do
  [[ " ${optional[*]} " == *" $p "* ]] || required+=("$p")
done
if [ ${#required[@]} -gt 0 ]; then
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${required[@]}"
fi
for p in "${missing[@]}"; do
  if [[ " ${optional[*]} " == *" $p "* ]]; then
    "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "$p" ||
      echo "install-deps: could not install $p (optional: the tests that use it will skip)" >&2
  fi
done
