#!/usr/bin/env bash
# Slurm backend test (issue 7, docs/sweeps.md "On a cluster (Slurm)"): starts a real one-node
# Slurm on localhost (Debian's slurmctld, slurmd, slurm-client, munge; installed when missing),
# runs scenarios/sweeps/slurm_smoke.ini through `swarmdrive sweep --backend slurm`, checks
# jobs.csv and every job folder, checks that a task Slurm kills for its time limit shows up as
# `timeout` / TIMEOUT (and a failing and a cancelled one as failed / FAILED and interrupted /
# CANCELLED), times the same sweep with the local backend, and stops every daemon it
# started by PID. Every wait has a timeout; any failure (including a Slurm that cannot be
# installed or started) exits non-zero.
#   scripts/slurm_test.sh [BUILD_DIR]        (default build/release)
# No systemd needed: the daemons run as root from a fresh temp folder (config, state, spool,
# munge key and socket), with cgroup-free process tracking (ProctrackType=proctrack/linuxproc,
# TaskPlugin=task/none) and ports 16817/16818.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
build=$(cd "${1:-build/release}" && pwd)
exe=$build/swarmdrive
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
log() { echo "slurm_test: $*" >&2; }
fail() {
  log "FAILED: $*"
  exit 1
}
[[ -x $exe ]] || fail "no executable $exe (build the swarmdrive target first)"

# --- packages -------------------------------------------------------------------------------
need=()
for cmd in slurmctld:slurmctld slurmd:slurmd sbatch:slurm-client munged:munge; do
  command -v "${cmd%%:*}" >/dev/null 2>&1 || need+=("${cmd#*:}")
done
if ((${#need[@]} > 0)); then
  log "installing ${need[*]}"
  [[ $(id -u) == 0 ]] || fail "need root to install ${need[*]}"
  t=$(date +%s)
  timeout 300 apt-get update -qq || fail "apt-get update"
  # policy-rc.d / invoke-rc.d: the packages' own services are not started without systemd.
  DEBIAN_FRONTEND=noninteractive timeout 600 apt-get install -y -qq "${need[@]}" >/dev/null ||
    fail "apt-get install ${need[*]}"
  log "installed in $(($(date +%s) - t)) s"
fi
for cmd in slurmctld slurmd sbatch scontrol squeue scancel munged; do
  command -v "$cmd" >/dev/null 2>&1 || fail "$cmd not found after installing"
done

# --- a fresh one-node cluster ---------------------------------------------------------------
dir=$(mktemp -d /tmp/swarmdrive_slurm.XXXXXX)

# Step daemons (slurmstepd) already running belong to someone else; any other at the end is ours.
stepd_before=" $(pgrep -x slurmstepd | tr '\n' ' ' || true) "

cleanup() {
  local rc=$?
  # Cancel what is still queued or running, so no job outlives the cluster.
  if [[ -n ${SLURM_CONF:-} ]] && [[ -f $dir/slurmctld.pid ]] &&
    kill -0 "$(cat "$dir/slurmctld.pid")" 2>/dev/null; then
    timeout 10 scancel --user="$(id -un)" 2>/dev/null || true
    for _ in $(seq 50); do
      [[ -z $(timeout 5 squeue -h 2>/dev/null) ]] && break
      sleep 0.2
    done
  fi
  for f in slurmd slurmctld munged; do
    local pid
    pid=$(cat "$dir/$f.pid" 2>/dev/null || true)
    if [[ -n $pid ]] && kill -0 "$pid" 2>/dev/null; then
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
    fi
  done
  local stepd
  for stepd in $(pgrep -x slurmstepd); do
    [[ $stepd_before == *" $stepd "* ]] || kill -9 "$stepd" 2>/dev/null || true
  done
  if ((rc != 0)); then
    for f in slurmctld slurmd munged; do
      [[ -f $dir/$f.log ]] && { echo "--- $f.log (last 15 lines)"; tail -n 15 "$dir/$f.log"; } >&2
    done
    log "kept $dir for inspection"
  else
    rm -rf "$dir"
  fi
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

chmod 0711 "$dir"
mkdir -p "$dir/state" "$dir/spool" "$dir/munge" "$dir/work"
chmod 0711 "$dir/munge"
dd if=/dev/urandom of="$dir/munge.key" bs=1024 count=1 status=none
chmod 0400 "$dir/munge.key"
socket=$dir/munge/munge.socket.2
munged --force --socket="$socket" --key-file="$dir/munge.key" --pid-file="$dir/munged.pid" \
  --log-file="$dir/munged.log" --seed-file="$dir/munged.seed" || fail "munged did not start"
timeout 10 bash -c "until [[ -S '$socket' ]]; do sleep 0.1; done" || fail "munged: no socket"

# The node as slurmd sees it (CPUs, sockets, cores, threads), named localhost; memory below free.
hw=$(slurmd -C | head -1 | sed -E 's/^NodeName=[^ ]+ //; s/ RealMemory=[0-9]+//')
mem=$(free -m | awk '/^Mem:/ {print $2}')
mem=$((mem > 1024 ? mem - 512 : mem / 2))
export SLURM_CONF=$dir/slurm.conf
cat >"$SLURM_CONF" <<EOF
ClusterName=swarmdrive-test
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
# Ended tasks stay known to scontrol for 5 min (the sweep polls scontrol; there is no accounting
# for sacct here), so --collect after a --no-wait submission sees every task's state.
MinJobAge=300
KillWait=5
InactiveLimit=0
NodeName=localhost $hw RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
t_start=$(date +%s)
slurmctld -i -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -N localhost -f "$SLURM_CONF" || fail "slurmd did not start"
timeout 30 bash -c 'until sinfo -h -N -o "%T" 2>/dev/null | grep -qE "^(idle|mixed|allocated)"; do sleep 0.5; done' ||
  fail "the node did not come up idle: $(sinfo -N 2>&1 | tail -n 2)"
log "one-node Slurm up in $(($(date +%s) - t_start)) s: $(sinfo -h -N -o '%N %c CPUs %T')"

# --- checks of a sweep's jobs.csv -----------------------------------------------------------
# check_csv OUT EXPECTED: EXPECTED is "job=status/slurm_state ..." for the jobs not ok/COMPLETED;
# every other row must be ok (slurm_state COMPLETED when the column is there) with a complete
# summary.json in its folder.
check_csv() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import csv, json, os, sys
out, expected = sys.argv[1], dict(e.split("=") for e in sys.argv[2].split())
rows = list(csv.DictReader(open(os.path.join(out, "jobs.csv"), newline="")))
bad = []
if len(rows) != 8:
    bad.append(f"{len(rows)} rows, expected 8")
for r in rows:
    slurm = r.get("slurm_state")
    got = r["status"] + ("/" + slurm if slurm is not None else "")
    want = expected.get(r["job"], "ok" + ("/COMPLETED" if slurm is not None else ""))
    if got != want:
        bad.append(f"{r['job']}: {got}, expected {want} (exit code {r['exit_code'] or '-'})")
    if r["status"] == "ok":
        summary = os.path.join(out, r["dir"], "summary.json")
        try:
            outcome = json.load(open(summary))["outcome"]
        except Exception as e:  # noqa: BLE001 - any reason is a failure here
            bad.append(f"{r['job']}: no complete {summary} ({e})")
for b in bad:
    print(f"slurm_test: {out}/jobs.csv: {b}", file=sys.stderr)
sys.exit(1 if bad else 0)
PY
}

sweep_file=scenarios/sweeps/slurm_smoke.ini
work=$dir/work

# --- 1. the sweep through Slurm, waiting for it ---------------------------------------------
t=$EPOCHREALTIME
status=0
timeout 600 "$exe" sweep "$sweep_file" --backend slurm --slurm.poll 1 --out "$work/slurm" || status=$?
t_slurm=$(awk "BEGIN {print $EPOCHREALTIME - $t}")
((status == 0)) || fail "slurm sweep: exit code $status (expected 0)"
check_csv "$work/slurm" "" || fail "slurm sweep: jobs.csv"
id1=$(cat "$work/slurm/slurm/job_id")
log "slurm backend: 8 jobs ok in $(printf %.1f "$t_slurm") s (Slurm job $id1):"
/usr/bin/python3 -c "import csv, sys
for r in csv.DictReader(open(sys.argv[1])):
    print(f\"  {r['job']:42} {r['status']:3} {r['slurm_state']:9} {r['outcome']:10} {r['wall_s']:>5} s\")" \
  "$work/slurm/jobs.csv" >&2

# --- 2. resume: nothing is resubmitted ------------------------------------------------------
status=0
timeout 120 "$exe" sweep "$sweep_file" --backend slurm --out "$work/slurm" 2>"$work/resume.err" || status=$?
((status == 0)) || fail "resume: exit code $status"
grep -q "nothing to submit" "$work/resume.err" || fail "resume: $(cat "$work/resume.err")"
[[ $(cat "$work/slurm/slurm/job_id") == "$id1" ]] || fail "resume: a new array was submitted"
check_csv "$work/slurm" "" || fail "resume: jobs.csv"

# --- 3. the same sweep with the local backend, 2 at a time ----------------------------------
t=$EPOCHREALTIME
status=0
timeout 600 "$exe" sweep "$sweep_file" --jobs 2 --out "$work/local" 2>"$work/local.err" || status=$?
t_local=$(awk "BEGIN {print $EPOCHREALTIME - $t}")
((status == 0)) || fail "local sweep: exit code $status: $(tail -n 3 "$work/local.err")"
check_csv "$work/local" "" || fail "local sweep: jobs.csv"

# --- 4. a failing and a cancelled task: --no-wait, scancel, --collect -----------------------
# A fake `run` (the SWARMDRIVE_SWEEP_CHILD test hook, docs/sweeps.md): density 300 seed 1 fails
# (exit 3), density 300 seed 2 hangs until it is cancelled, every other job writes a summary.
cat >"$work/fake_run.sh" <<'SH'
#!/bin/bash
out=; seed=; density=
while (($#)); do
  case $1 in --out) out=$2; shift;; --seed) seed=$2; shift;; --density) density=$2; shift;; esac
  shift
done
mkdir -p "$out"
if [[ $density == 300 && $seed == 1 ]]; then echo "fake failure" >&2; exit 3; fi
if [[ $density == 300 && $seed == 2 ]]; then touch "$out/started"; exec sleep 300; fi
echo '{"outcome": "completed", "goal_reached": true, "collisions": 0}' >"$out/summary.json"
SH
chmod +x "$work/fake_run.sh"
# A one-job sweep whose job hangs past its Slurm time limit (1 minute, Slurm's smallest; the
# controller checks limits every ~30 s): it runs alongside and is checked at the end.
cat >"$work/timeout.ini" <<INI
[sweep]
scenarios = $repo/scenarios/side_street_junction.ini
seed = 2
[density]
side_street_junction = 300
INI
id3=$(SWARMDRIVE_SWEEP_CHILD=$work/fake_run.sh timeout 60 "$exe" sweep "$work/timeout.ini" \
  --backend slurm --slurm.time 1 --no-wait --out "$work/timeout" 2>"$work/timeout.err") ||
  fail "--no-wait (time limit): $(cat "$work/timeout.err")"
id2=$(SWARMDRIVE_SWEEP_CHILD=$work/fake_run.sh timeout 60 "$exe" sweep "$sweep_file" \
  --backend slurm --no-wait --out "$work/faults" 2>"$work/faults.err") ||
  fail "--no-wait: $(cat "$work/faults.err")"
[[ $id2 =~ ^[0-9]+$ ]] || fail "--no-wait printed '$id2', expected a job id"
hang=$work/faults/side_street_junction/swarmdrive/d300_s2/started
timeout 120 bash -c "until [[ -f '$hang' ]]; do sleep 0.5; done" || fail "the hanging job never started"
task=$(/usr/bin/python3 -c "import json,sys; t=json.load(open(sys.argv[1]))['tasks']; \
print([i for i, x in enumerate(t) if x['job'].endswith('d300_s2')][0])" "$work/faults/slurm/tasks.json")
scancel "${id2}_$task" || fail "scancel ${id2}_$task"
timeout 120 bash -c "while squeue -h -j $id2 2>/dev/null | grep -q .; do sleep 0.5; done" ||
  fail "job $id2 did not end after scancel"
status=0
timeout 120 "$exe" sweep "$sweep_file" --backend slurm --collect --out "$work/faults" || status=$?
((status == 3)) || fail "--collect after a failure: exit code $status (expected 3)"
check_csv "$work/faults" "side_street_junction/swarmdrive/d300_s1=failed/FAILED \
side_street_junction/swarmdrive/d300_s2=interrupted/CANCELLED" || fail "--collect: jobs.csv"
grep -q "interrupted (Slurm CANCELLED)" "$work/faults/report.md" || fail "report.md lacks the state"

# The task past its time limit: TIMEOUT, status timeout, exit code 3.
timeout 180 bash -c "while squeue -h -j $id3 2>/dev/null | grep -q .; do sleep 1; done" ||
  fail "job $id3 was not stopped at its time limit"
status=0
timeout 120 "$exe" sweep "$work/timeout.ini" --backend slurm --collect --out "$work/timeout" \
  2>"$work/timeout.err" || status=$?
((status == 3)) || fail "--collect after a time limit: exit code $status (expected 3)"
/usr/bin/python3 - "$work/timeout/jobs.csv" <<'PY' || fail "time limit: jobs.csv"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1], newline="")))
ok = len(rows) == 1 and (rows[0]["status"], rows[0]["slurm_state"]) == ("timeout", "TIMEOUT")
if not ok:
    print(f"slurm_test: {sys.argv[1]}: {rows}, expected one job timeout/TIMEOUT", file=sys.stderr)
sys.exit(0 if ok else 1)
PY
log "failed, cancelled and timed-out tasks: failed/FAILED, interrupted/CANCELLED, timeout/TIMEOUT"

printf 'slurm_test: passed. slurm_smoke.ini (8 jobs): slurm backend %.1f s (max 2 tasks at a time, poll 1 s), local backend --jobs 2 %.1f s\n' \
  "$t_slurm" "$t_local"
