#!/usr/bin/env bash
# `swarm run --slurm` on a real three-node Slurm cluster (cluster.sh: each node
# in network, UTS and mount namespaces of its own, with its own slurmd):
#   a. an sbatch job over 3 nodes runs the world and the monitor on the first node
#      and one `swarm agents` step per node (DDS Security on); its metrics.csv and
#      poses.csv equal a one-host run of the same seed byte for byte;
#   b. scancel during such a run leaves no process on any node;
#   c. outside an allocation: one line, exit 2.
# Usage (as root): tests/slurm/run_slurm_test.sh BIN_DIR WORK_DIR
# Exit 0 passed, 1 failed, 77 skipped (not root, no Slurm packages, no namespaces).
set -u
BIN=$(cd "${1:?usage: run_slurm_test.sh BIN_DIR WORK_DIR}" && pwd) || exit 1
WORK=${2:?usage: run_slurm_test.sh BIN_DIR WORK_DIR}
HERE=$(cd "$(dirname "$0")" && pwd)
skip() { echo "run_slurm: skipped: $*"; exit 77; }
fail() { echo "run_slurm: FAIL: $*" >&2; exit 1; }
say() { echo "run_slurm: $*"; }
for exe in swarm world_server monitor robot_agent; do
  [ -x "$BIN/$exe" ] || fail "$BIN/$exe is missing: build it first"
done
source "$HERE/cluster.sh"
# The nodes' copies of the run folders (/tmp/swarm-slurm-<job>-<node>/, named in hosts.json).
node_copies() {
  python3 -c 'import json, os, sys
for f in sys.argv[1:]:
    for h in json.load(open(f)).get("hosts", []):
        d = os.path.dirname(h.get("remote_dir", ""))
        if os.path.basename(d).startswith("swarm-slurm-"): print(d)' "$WORK"/*/hosts.json 2>/dev/null
}
trap 'cluster_down; node_copies | xargs -r rm -rf; rm -rf "$WORK"' EXIT
trap 'exit 130' INT TERM
rm -rf "$WORK"
mkdir -p "$WORK"
WORK=$(cd "$WORK" && pwd)
ROBOTS=6
STEPS=3000
SEED=5

# --- c. outside an allocation (before the cluster: no Slurm needed).
env -u SLURM_JOB_ID -u SLURM_JOB_NODELIST "$BIN/swarm" run --robots 2 --steps 10 --slurm --out "$WORK/none" >"$WORK/c.out" 2>"$WORK/c.err"
rc=$?
[ $rc = 2 ] && [ "$(wc -l <"$WORK/c.err")" = 1 ] && grep -q "not inside a Slurm allocation" "$WORK/c.err" ||
  fail "c: outside an allocation: exit $rc: $(cat "$WORK/c.err")"
[ ! -e "$WORK/none" ] || fail "c: a run folder was made"

"$BIN/swarm" run --robots $ROBOTS --steps $STEPS --seed $SEED --out "$WORK/one" --quiet || fail "the one-host run failed"
cluster_up 3 "$WORK/cluster"
say "cluster up: $(on node1 sinfo -h -N -o '%N %t' | tr '\n' ' ')"

script() {  # script STEPS OUT: the sbatch script of a distributed run
  cat <<SH
#!/bin/sh
#SBATCH --nodes=3
#SBATCH --ntasks-per-node=1
exec "$BIN/swarm" run --robots $ROBOTS --steps $1 --seed $SEED --out "$2" --slurm
SH
}
wait_gone() {
  local t
  for t in $(seq $(($2 * 5))); do
    [ -z "$(on node1 squeue -h -j "$1" 2>/dev/null)" ] && return 0
    sleep 0.2
  done
  return 1
}

# --- a. three nodes against one host.
script $STEPS "$WORK/split" >"$WORK/split.sh"
T0=$(date +%s.%N)
J=$(on node1 sbatch --parsable --output="$WORK/split-%j.log" "$WORK/split.sh") || fail "a: sbatch failed"
wait_gone "$J" 300 || fail "a: job $J still in the queue after 300 s: $(tail -n 5 "$WORK/split-$J.log")"
T1=$(date +%s.%N)
grep -q '"status": *"completed"' "$WORK/split/summary.json" 2>/dev/null || fail "a: the run did not complete: $(tail -n 8 "$WORK/split-$J.log")"
grep -q '"security": *"on"' "$WORK/split/summary.json" || fail "a: DDS Security was not on"
for f in metrics.csv poses.csv; do
  cmp -s "$WORK/one/$f" "$WORK/split/$f" || fail "a: $f of the 3-node run differs from the one-host run's"
done
for n in node1 node2 node3; do
  [ -s "$WORK/split/logs/agents-$n.log" ] || fail "a: no log of $n's agents"
  grep -q "\"$n\"" "$WORK/split/hosts.json" || fail "a: $n not in hosts.json"
done
FIRST=$(sed -n 's/.*running (the world.s first step) at \([0-9.]*\) s.*/\1/p' "$WORK/split/logs/hosts.log" | sort -n | tail -n 1)
say "a. passed: 3 nodes (world on node1, one swarm agents step per node, security on) = one host, byte for byte; first step ${FIRST:-?} s after the launch; job $(awk -v a="$T0" -v b="$T1" 'BEGIN {printf "%.1f", b - a}') s"

# --- b. scancel mid-run: nothing left on any node.
script 1000000 "$WORK/cut" >"$WORK/cut.sh"
J=$(on node1 sbatch --parsable --output="$WORK/cut-%j.log" "$WORK/cut.sh") || fail "b: sbatch failed"
for _ in $(seq 600); do
  read -r step _ 2>/dev/null <"$WORK/cut/progress" && [ "${step:-0}" -gt 500 ] && break
  sleep 0.2
done
[ "${step:-0}" -gt 500 ] || fail "b: the run did not pass step 500 within 120 s: $(tail -n 5 "$WORK/cut-$J.log")"
on node1 scancel "$J" || fail "b: scancel failed"
wait_gone "$J" 120 || fail "b: job $J still in the queue 120 s after scancel"
left=""
for _ in $(seq 300); do
  left=$(strays)
  [ -z "$left" ] && break
  sleep 0.2
done
[ -z "$left" ] || fail "b: processes left 60 s after scancel: $left"
say "b. passed: scancel at step $step: no process left on any node"
say "passed"
