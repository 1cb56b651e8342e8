#!/usr/bin/env bash
# CI smoke sweep (issue 4): runs scenarios/sweeps/smoke.ini (2 scenarios x 2 densities x 2 seeds,
# 15 s each; ~1.5 min on 2 cores) and checks its jobs.csv: every job ran (status ok) and none
# had a collision. Exits non-zero otherwise, printing the offending rows.
#   scripts/ci_smoke_sweep.sh [BUILD_DIR] [OUT_DIR]    (defaults: build/release, a temp folder)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
out=${2:-$(mktemp -d /tmp/swarmdrive_smoke_sweep.XXXXXX)}
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
expected=$("$build/swarmdrive" sweep scenarios/sweeps/smoke.ini --out "$out" --dry-run | grep -c '^run ')
status=0
"$build/swarmdrive" sweep scenarios/sweeps/smoke.ini --out "$out" --jobs "$(nproc)" || status=$?
csv=$out/jobs.csv
if [[ ! -f $csv ]]; then
  echo "ci_smoke_sweep: no $csv (sweep exit code $status)" >&2
  exit 1
fi
/usr/bin/python3 - "$csv" "$status" "$expected" <<'PY'
import csv, sys
path, status, expected = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
rows = list(csv.DictReader(open(path, newline="")))
bad = [r for r in rows if r["status"] != "ok" or r["collisions"] != "0"]
for r in bad:
    print(f"ci_smoke_sweep: {r['job']}: status {r['status']}, exit code {r['exit_code'] or '-'}, "
          f"outcome {r['outcome'] or '-'}, collisions {r['collisions'] or '-'}", file=sys.stderr)
ok = len(rows) == expected and not bad and status == 0
print(f"ci_smoke_sweep: {len(rows)} of {expected} jobs, {len(rows) - len(bad)} ran without collision, "
      f"sweep exit code {status}: {'passed' if ok else 'FAILED'}")
sys.exit(0 if ok else 1)
PY
echo "ci_smoke_sweep: report: $out/report.md"
