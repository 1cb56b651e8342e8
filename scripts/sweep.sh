#!/usr/bin/env bash
# Sets up, builds and runs the density sweep of the shipped scenarios (scenarios/sweeps/density.ini:
# every shipped density x 5 seeds, swarmdrive and SUMO's own driver side by side), then draws the
# sweep figures. Outputs in runs/sweeps/density/ (report.md, jobs.csv, plots/). Running it again
# resumes: finished jobs are skipped.
#   scripts/sweep.sh                              # the density sweep
#   scripts/sweep.sh scenarios/sweeps/smoke.ini   # another sweep file
#   scripts/sweep.sh scenarios/sweeps/density.ini --jobs 4 --out runs/d4
# Extra arguments go to `swarmdrive sweep` (docs/sweeps.md). Exit code: that of the sweep.
set -euo pipefail
cd "$(dirname "$0")/.."
sweep_file=scenarios/sweeps/density.ini
if [[ $# -gt 0 && $1 != -* ]]; then
  sweep_file=$1
  shift
fi
scripts/setup.sh
scripts/build.sh release
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
# The output folder: the user's --out, else the sweep's default (runs/sweeps/<stem>).
out=runs/sweeps/$(basename "$sweep_file" .ini)
out_args=(--out "$out")
args=("$@")
for ((i = 0; i < ${#args[@]}; ++i)); do
  case ${args[i]} in
    --out) out=${args[i + 1]:-$out} out_args=() ;;
    --out=*) out=${args[i]#--out=} out_args=() ;;
  esac
done
status=0
build/release/swarmdrive sweep "$sweep_file" "${out_args[@]}" "$@" || status=$?
if [[ -f $out/jobs.csv && -f scripts/plot_sweep.py ]]; then
  /usr/bin/python3 scripts/plot_sweep.py "$out" || echo "sweep.sh: plotting failed" >&2
fi
echo "sweep.sh: report: $out/report.md" >&2
exit "$status"
