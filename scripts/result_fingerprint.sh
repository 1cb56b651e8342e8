#!/usr/bin/env bash
# Usage: scripts/result_fingerprint.sh BUILD_DIR OUT_DIR — the planner's results with every timing
# stripped, to prove a speed change leaves them bit for bit the same: build the commit before and
# after, run this for both and `diff -r` the two OUT_DIRs. Writes plan JSONs of every tests/data
# snapshot × seeds 1, 2 (1 thread; seed 1 also with 2 threads), swarms included, and the cycles.csv
# (without plan_ms) of 15 s of side_street_junction and suburban_main.
set -euo pipefail
b=$(cd "$1" && pwd); mkdir -p "$2"; out=$(cd "$2" && pwd)
cd "$(dirname "$0")/.."
for f in tests/data/*.json; do
  n=$(basename "$f" .json)
  for s in 1 2; do
    "$b/swarmdrive" plan "$f" --seed $s --swarms 2>/dev/null | /usr/bin/python3 -c '
import json,sys
d=json.loads(sys.stdin.read()); d.pop("timing_ms",None); d["plan"].pop("wall_ms",None)
print(json.dumps(d,sort_keys=True))' > "$out/plan_${n}_s$s.json" || echo "plan failed: $f" > "$out/plan_${n}_s$s.json"
  done
  "$b/swarmdrive" plan "$f" --seed 1 --threads 2 --swarms 2>/dev/null | /usr/bin/python3 -c '
import json,sys
d=json.loads(sys.stdin.read()); d.pop("timing_ms",None); d["plan"].pop("wall_ms",None); d.pop("threads",None)
print(json.dumps(d,sort_keys=True))' > "$out/plan_${n}_s1_t2.json" || true
done
for sc in side_street_junction suburban_main; do
  "$b/swarmdrive" run scenarios/$sc.ini --sim.duration 15 --out "$out/run_$sc" >/dev/null 2>&1 || true
  /usr/bin/python3 - "$out/run_$sc/cycles.csv" > "$out/cycles_$sc.csv" <<'PY'
import csv,sys
r=list(csv.reader(open(sys.argv[1])))
i=r[0].index("plan_ms")
for row in r: print(",".join(row[:i]+row[i+1:]))
PY
  rm -rf "$out/run_$sc"
done
echo "outputs in $out"
