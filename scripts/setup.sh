#!/usr/bin/env bash
# Installs the Debian packages swarmdrive needs to build and test. Idempotent: packages already
# present are not reinstalled, and apt-get runs only when something is missing (as root, or via
# sudo when available).
set -euo pipefail

PACKAGES=(
  build-essential cmake ccache git pkg-config
  libeigen3-dev libboost-program-options-dev nlohmann-json3-dev
  # Boost.Process (header-only) needs Boost.Filesystem: the libtraci Bridge starts SUMO with it.
  libboost-filesystem-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcgal-dev
  # pugixml: the one XML parser for every XML swarmdrive reads (.sumocfg, route files; issue 14).
  libpugixml-dev
  # zlib: sumo::NetFile reads gzipped networks (.net.xml.gz).
  zlib1g-dev
  sumo sumo-tools
  python3 python3-matplotlib
  # pagmo2: only the benchmark comparing our PSO with a generic one (tests/bench) links it.
  libpagmo-dev
  # sumo-gui headless (--gui under xvfb-run, screenshot tests).
  xvfb xauth
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO="sudo"
  else
    echo "setup: error: packages missing (${missing[*]}) and not root; run as root or install them" >&2
    exit 2
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
