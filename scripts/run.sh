#!/usr/bin/env bash
# Sets up, builds and runs the default scenario: the paper's scenario I (suburban main street
# with parked cars on both sides, moving traffic), headless. Outputs in runs/suburban_main/.
# Extra arguments go to `swarmdrive run` (e.g. --duration 20, --planner.particles 120).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
build/release/swarmdrive run scenarios/suburban_main.ini --overwrite "$@"
