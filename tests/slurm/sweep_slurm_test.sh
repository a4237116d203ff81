#!/usr/bin/env bash
# `swarm sweep --slurm` on a real one-node Slurm cluster (cluster.sh: munged,
# slurmctld, slurmd from Debian's packages, in namespaces of their own):
#   a. a job array sweep's results.csv, cells.csv and sweep.sqlite equal a local
#      sweep's of the same file (wall times aside);
#   b. scancel of the array in the middle, then --resume: equal to the uninterrupted
#      sweep; --status names the stopped tasks and their logs; no process left;
#   c. a task that cannot write the sweep folder fails with one line, and the
#      submitter and --status name that task and its log (exit 1);
#   d. bad sbatch options, an option that is no option, or no sbatch in PATH:
#      one line, exit 2, nothing submitted.
# Usage (as root): tests/slurm/sweep_slurm_test.sh BIN_DIR WORK_DIR
# Exit 0 passed, 1 failed, 77 skipped (not root, no Slurm packages, no namespaces).
set -u
BIN=$(cd "${1:?usage: sweep_slurm_test.sh BIN_DIR WORK_DIR}" && pwd) || exit 1
WORK=${2:?usage: sweep_slurm_test.sh BIN_DIR WORK_DIR}
HERE=$(cd "$(dirname "$0")" && pwd)
skip() { echo "sweep_slurm: skipped: $*"; exit 77; }
fail() { echo "sweep_slurm: FAIL: $*" >&2; exit 1; }
say() { echo "sweep_slurm: $*"; }
for exe in swarm world_server monitor robot_agent; do
  [ -x "$BIN/$exe" ] || fail "$BIN/$exe is missing: build it first"
done
source "$HERE/cluster.sh"
trap 'cluster_down; rm -rf "$WORK"' EXIT
trap 'exit 130' INT TERM

rm -rf "$WORK"
mkdir -p "$WORK"
WORK=$(cd "$WORK" && pwd)
cluster_up 1 "$WORK/cluster"
say "cluster up: $(on node1 sinfo -h -N -o '%N %t %c' | tr '\n' ' ')"

# A small sweep: 2 cells x 3 seeds, 5 robots, 3,000 steps.
cat >"$WORK/small.yaml" <<'YAML'
set: {robots: 5, sample_interval: 500}
vary: {beta: [1, 2]}
seeds: 1-3
steps: 3000
YAML
S=$WORK/small.yaml

wait_gone() {  # wait_gone JOB SECONDS: until squeue shows nothing of JOB
  local t
  for t in $(seq $(($2 * 5))); do
    [ -z "$(on node1 squeue -h -j "$1" 2>/dev/null)" ] && return 0
    sleep 0.2
  done
  return 1
}
no_strays() {  # no_strays SECONDS: no process of a job left in the node's namespaces
  local t
  for t in $(seq $(($1 * 5))); do
    [ -z "$(strays)" ] && return 0
    sleep 0.2
  done
  return 1
}

# --- a. local sweep against the job array.
T0=$(date +%s.%N)
"$BIN/swarm" sweep "$S" --out "$WORK/local" --jobs 2 >"$WORK/local.out" 2>&1 || fail "a: the local sweep failed: $(tail -n 3 "$WORK/local.out")"
T1=$(date +%s.%N)
on node1 "$BIN/swarm" sweep "$S" --out "$WORK/array" --slurm --chunk 2 >"$WORK/array.out" 2>&1
rc=$?
T2=$(date +%s.%N)
[ $rc = 0 ] || fail "a: swarm sweep --slurm exited $rc: $(tail -n 5 "$WORK/array.out")"
grep -q "job [0-9]* submitted: 3 array tasks" "$WORK/array.out" || fail "a: no submission line: $(head -n 3 "$WORK/array.out")"
python3 "$HERE/same_sweep.py" "$WORK/local" "$WORK/array" >"$WORK/a.cmp" || fail "a: $(cat "$WORK/a.cmp")"
no_strays 30 || fail "a: processes left after the array: $(strays)"
say "a. passed: job array = local sweep ($(cat "$WORK/a.cmp")); wall: local $(awk -v a="$T0" -v b="$T1" 'BEGIN {printf "%.1f", b - a}') s, array $(awk -v a="$T1" -v b="$T2" 'BEGIN {printf "%.1f", b - a}') s"

# --- b. scancel in the middle, then --resume.
OUT=$(on node1 "$BIN/swarm" sweep "$S" --out "$WORK/cut" --slurm --chunk 1 --array-parallel 1 --no-wait 2>&1) || fail "b: --no-wait submission failed: $OUT"
J=$(echo "$OUT" | tail -n 1)
[[ "$J" =~ ^[0-9]+$ ]] || fail "b: --no-wait did not end with the job id: $OUT"
done_runs() { find "$WORK/cut/runs" -name summary.json 2>/dev/null | xargs -r grep -l '"status": *"completed"' 2>/dev/null | wc -l; }
for _ in $(seq 600); do [ "$(done_runs)" -ge 2 ] && break; sleep 0.2; done
[ "$(done_runs)" -ge 2 ] || fail "b: no two runs finished within 120 s: $(on node1 squeue 2>&1 | tr '\n' ';')"
on node1 scancel "$J" || fail "b: scancel $J failed"
wait_gone "$J" 120 || fail "b: job $J still in the queue 120 s after scancel"
no_strays 60 || fail "b: processes left 60 s after scancel: $(strays)"
DONE_AT_CANCEL=$(done_runs)
[ "$DONE_AT_CANCEL" -lt 6 ] || fail "b: every run had finished before scancel: the check checks nothing"
on node1 "$BIN/swarm" sweep "$WORK/cut" --status >"$WORK/b.status" 2>&1
rc=$?
[ $rc = 1 ] || fail "b: --status after scancel exited $rc (expected 1): $(cat "$WORK/b.status")"
grep -qE "task [0-9]+ \(${J}_[0-9]+\): (stopped|lost).*log $WORK/cut/slurm/task-${J}_[0-9]+.log" "$WORK/b.status" ||
  fail "b: --status does not name the stopped tasks and their logs: $(cat "$WORK/b.status")"
on node1 "$BIN/swarm" sweep "$S" --out "$WORK/cut" --slurm --resume --chunk 2 >"$WORK/b.out" 2>&1
rc=$?
[ $rc = 0 ] || fail "b: --resume exited $rc: $(tail -n 5 "$WORK/b.out")"
grep -q "($((6 - DONE_AT_CANCEL)) runs, $DONE_AT_CANCEL kept)" "$WORK/b.out" || fail "b: --resume did not submit only the missing runs: $(head -n 3 "$WORK/b.out")"
python3 "$HERE/same_sweep.py" "$WORK/local" "$WORK/cut" >"$WORK/b.cmp" || fail "b: resumed != uninterrupted: $(cat "$WORK/b.cmp")"
on node1 "$BIN/swarm" sweep "$WORK/cut" --status >"$WORK/b.status2" 2>&1 || fail "b: --status after the resume exited $?: $(cat "$WORK/b.status2")"
say "b. passed: scancel after $DONE_AT_CANCEL of 6 runs, no process left; --status named the stopped tasks; --resume submitted the other $((6 - DONE_AT_CANCEL)): equal to the local sweep"

# --- c. a task that cannot write the sweep folder (read-only on its node).
mkdir -p "$WORK/ro/runs"
on node1 mount --bind "$WORK/ro/runs" "$WORK/ro/runs" && on node1 mount -o remount,ro,bind "$WORK/ro/runs" ||
  fail "c: cannot make a read-only folder in the node's mount namespace"
on node1 "$BIN/swarm" sweep "$S" --out "$WORK/ro" --slurm --chunk 3 >"$WORK/c.out" 2>&1
rc=$?
[ $rc = 1 ] || fail "c: a sweep whose tasks cannot write exited $rc (expected 1): $(cat "$WORK/c.out")"
J=$(sed -n 's/.*: job \([0-9]*\) submitted.*/\1/p' "$WORK/c.out" | head -n 1)
grep -qE "task 0 \(${J}_0\): failed \(exit 1\) on node1: log $WORK/ro/slurm/task-${J}_0.log: swarm sweep: task ${J}_0 on node1: cannot write $WORK/ro/runs/.*Read-only file system.*shares" "$WORK/c.out" ||
  fail "c: the failed task and its log are not named: $(cat "$WORK/c.out")"
[ "$(grep -c "swarm sweep: task" "$WORK/ro/slurm/task-${J}_0.log")" -ge 1 ] || fail "c: the task's log lacks its line"
on node1 "$BIN/swarm" sweep "$WORK/ro" --status >"$WORK/c.status" 2>&1
rc=$?
[ $rc = 1 ] && grep -q "task 1 (${J}_1): failed (exit 1)" "$WORK/c.status" || fail "c: --status exited $rc: $(cat "$WORK/c.status")"
on node1 umount "$WORK/ro/runs"
say "c. passed: tasks that cannot write fail with one line; the sweep and --status name them with their logs (exit 1)"

# --- d. bad Slurm options, no sbatch: one line, exit 2, nothing submitted.
before=$(on node1 squeue -h | wc -l)
check_bad() {  # check_bad NAME WANT_PATTERN COMMAND...
  local name=$1 want=$2
  shift 2
  "$@" >"$WORK/d.out" 2>"$WORK/d.err"
  local rc=$?
  [ $rc = 2 ] || fail "d: $name: exit $rc (expected 2): $(cat "$WORK/d.err" "$WORK/d.out")"
  [ "$(wc -l <"$WORK/d.err")" = 1 ] || fail "d: $name: not one line: $(cat "$WORK/d.err")"
  grep -q -- "$want" "$WORK/d.err" || fail "d: $name: the line does not say '$want': $(cat "$WORK/d.err")"
  [ ! -e "$WORK/bad/slurm/jobs.csv" ] || fail "d: $name: something was submitted"
  [ "$(on node1 squeue -h | wc -l)" = "$before" ] || fail "d: $name: a job is in the queue"
}
check_bad "an unknown partition" "sbatch refuses the job" on node1 "$BIN/swarm" sweep "$S" --out "$WORK/bad" --slurm --slurm-opt=--partition=nosuch
check_bad "an unknown sbatch option" "sbatch refuses the job" on node1 "$BIN/swarm" sweep "$S" --out "$WORK/bad" --slurm --slurm-opt=--no-such-option
check_bad "not an option" "value 'main'" on node1 "$BIN/swarm" sweep "$S" --out "$WORK/bad" --slurm --slurm-opt main
printf 'vary: {beta: [1]}\nseeds: [1]\nslurm: {chunk: 0}\n' >"$WORK/badblock.yaml"
check_bad "a bad slurm: block" "slurm.chunk" on node1 "$BIN/swarm" sweep "$WORK/badblock.yaml" --out "$WORK/bad" --slurm
check_bad "no sbatch" "sbatch not found" on node1 env PATH=/nonexistent "$BIN/swarm" sweep "$S" --out "$WORK/bad" --slurm
say "d. passed: bad options, a bad slurm: block and a missing sbatch: one line, exit 2, nothing submitted"
no_strays 30 || fail "processes left at the end: $(strays)"
say "passed"
