#!/usr/bin/env bash
# Installs every Debian 12 package that kicklab's build, tests and benchmarks need. Idempotent: quiet and
# quick when everything is already there. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libode-dev            # physics, the engine rcssserver3d uses (0.16, double precision)
  libeigen3-dev         # linear algebra
  libasio-dev           # networking (standalone asio)
  libcli11-dev          # command line
  libfmt-dev libspdlog-dev
  nlohmann-json3-dev    # JSON (bench output, histories)
  libtomlplusplus-dev   # TOML (data files: robots, simulator settings, parameters)
  zlib1g-dev            # gzip replays (the monitor log, as RoboViz reads it)
  libboost-dev          # Boost.Beast (header-only): the browser viewer's HTTP and WebSocket server
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin  # optimization on MPI ranks (`mpirun -np N kicklab optimize ...`)
  libcairo2-dev         # `kicklab plot`: PNG plots of optimization runs
  libpagmo-dev          # test-only: the reference CMA-ES that src/opt/cmaes is checked against
  clang libclang-rt-14-dev  # libFuzzer targets
  chromium fonts-liberation  # the viewer's end-to-end test (headless, driven by playwright-core from npm)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "install-deps: done"
fi

# The browser viewer's npm packages, exactly as locked (the build then runs offline from node_modules).
# Installed when node_modules is missing or older than the lock file: npm writes its record of what it
# installed, node_modules/.package-lock.json, last.
viewer="$(cd "$(dirname "$0")/.." && pwd)/viewer"
if [ -f "$viewer/package-lock.json" ]; then
  installed="$viewer/node_modules/.package-lock.json"
  if [ ! -f "$installed" ] || [ "$viewer/package-lock.json" -nt "$installed" ]; then
    if command -v npm >/dev/null 2>&1; then
      echo "install-deps: npm ci in viewer/"
      (cd "$viewer" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
    else
      echo "install-deps: npm not found; the browser viewer's page will not be built (install Node.js 18+ and npm)"
    fi
  fi
fi
