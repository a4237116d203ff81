#!/usr/bin/env bash
# Benchmarks of the emulator. Not part of ctest. Prints one line per figure:
# "bench <name> <figure> <value> <unit>".
#
#   tests/bench/bench.sh [all|quick|startup|lockstep|big|floor|realtime|latency|monitor|faults] [BUILD_DIR]
#
# quick (what .ci/run prints): start-up at 20 agents and the floor ratio at
# 20 x 20,000 steps; a figure more than 3 times its README value prints a
# WARNING line (figures are never a failure: this machine is shared and noisy).
# Medians over REPEAT runs (default 3); realtime sizes from SIZES (default
# "100 300 1000 2000"). Read ratios and medians.
set -euo pipefail
what=${1:-all}
build=${2:-build}
bin="$build/bin"
repeat=${REPEAT:-3}
sizes=${SIZES:-"100 300 1000 2000"}
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$(mktemp -d /tmp/swarm-bench.XXXXXX)
trap 'rm -rf "$out"' EXIT

json() { python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {}, {'j': j}))" "$1" "$2"; }
median() { sort -g | awk '{a[NR]=$1} END{print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }

# The README's value of a figure: the number in the cell after the one that
# names it in backticks (a row of the performance table), or nothing.
readme_value() {
  grep -F "\`$1\`" "$root/README.md" 2>/dev/null | head -1 |
    awk -F'|' '{for (i = 1; i < NF; i++) if (index($i, "`'"$1"'`")) {print $(i + 1); exit}}' |
    grep -oE '[0-9]+(\.[0-9]+)?' | head -1 || true
}

# Prints a warning when `value` is more than 3 times the README's figure `key`.
check_against_readme() {  # key value
  local ref; ref=$(readme_value "$1")
  [ -z "$ref" ] && return 0
  if python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) > 3 * float(sys.argv[2]) else 1)" "$2" "$ref"; then
    echo "WARNING: bench $1 = $2 is more than 3 times the README's $ref (a regression, or a very busy machine)"
  fi
}

startup() {  # robots: launch to first step, median of REPEAT runs of 100 steps
  local n=$1 figs=()
  for r in $(seq "$repeat"); do
    "$bin/swarm" run --robots "$n" --steps 100 --seed "$r" --out "$out/su-$n-$r" --quiet >/dev/null
    figs+=("$(json "$out/su-$n-$r/summary.json" "round(j['startup_s'], 3)")")
  done
  local med; med=$(printf '%s\n' "${figs[@]}" | median)
  echo "bench startup_$n startup_s_median $med s (runs: ${figs[*]})"
  check_against_readme "startup_$n" "$med"
}

lockstep() {  # robots steps
  local n=$1 steps=$2 walls=()
  for r in $(seq "$repeat"); do
    "$bin/swarm" run --robots "$n" --steps "$steps" --seed "$r" --out "$out/ls-$n-$r" --quiet >/dev/null || true
    walls+=("$(json "$out/ls-$n-$r/summary.json" "j['world_wall_s']")")
  done
  local med; med=$(printf '%s\n' "${walls[@]}" | median)
  echo "bench lockstep_${n}x${steps} world_wall_s_median $med s (runs: ${walls[*]})"
  echo "bench lockstep_${n}x${steps} steps_per_s $(python3 -c "print(round($steps/$med))") steps/s"
  local launch=()
  for r in $(seq "$repeat"); do launch+=("$(json "$out/ls-$n-$r/summary.json" "round(j['wall_s'],3)")"); done
  local lmed; lmed=$(printf '%s\n' "${launch[@]}" | median)
  echo "bench lockstep_${n}x${steps} launch_to_exit_s_median $lmed s (runs: ${launch[*]})"
  check_against_readme "lockstep_${n}x${steps}" "$lmed"
}

realtime() {  # robots
  local n=$1 dir="$out/rt-$n" steps=${RT_STEPS:-2000}
  "$bin/swarm" run --robots "$n" --steps "$steps" --mode realtime --set step_ms=10 --out "$dir" --quiet >/dev/null 2>&1 &
  local pid=$!
  # Sample memory half way through the stepping phase.
  while [ ! -f "$dir/progress" ] && kill -0 $pid 2>/dev/null; do sleep 0.2; done
  local half=$((steps / 2)) step=0
  while kill -0 $pid 2>/dev/null; do
    step=$(cut -d' ' -f1 "$dir/progress" 2>/dev/null || echo 0)
    [ "$step" -ge "$half" ] && break
    sleep 0.2
  done
  local pss=0 count=0
  for p in $(pgrep -x robot_agent); do
    if tr '\0' ' ' < /proc/$p/cmdline 2>/dev/null | grep -q "$dir/"; then
      v=$(awk '/^Pss:/{print $2}' /proc/$p/smaps_rollup 2>/dev/null || echo)
      [ -n "$v" ] && { pss=$((pss + v)); count=$((count + 1)); }
    fi
  done
  wait $pid || true
  local s="$dir/summary.json"
  echo "bench realtime_$n startup_s $(json "$s" "round(j['startup_s'],2)") s"
  echo "bench realtime_$n real_time_factor $(json "$s" "round(j.get('real_time_factor',0),3)")"
  echo "bench realtime_$n world_cpu_share $(json "$s" "round(j.get('world_cpu_share',0),3)") of one core"
  echo "bench realtime_$n agents_cpu_s $(json "$s" "round(j['cpu_s']['agents'],1)") s (all agents, whole run)"
  [ "$count" -gt 0 ] && echo "bench realtime_$n pss_per_agent $((pss / count)) kB (mean of $count agents)"
  echo "bench realtime_$n status $(json "$s" "j['status']")"
  local behind; behind=$(grep -c ',monitor_behind,' "$dir/events.csv" || true)
  echo "bench realtime_$n monitor_behind_events $behind"
}

latency() {
  local dir="$out/lat"
  "$bin/swarm" run --robots 200 --steps "${LAT_STEPS:-3000}" --mode realtime --realtime-delivery immediate \
    --set step_ms=10 --out "$dir" --quiet ${LAT_ARGS:-} >/dev/null 2>&1
  python3 - "$dir/logs/agents.log" <<'PY'
import re, sys
us = []
for line in open(sys.argv[1], errors="replace"):
    m = re.search(r"radio_latency_us (\S+)", line)
    if m:
        us += [float(x) for x in m.group(1).split(",") if x]
us.sort()
if not us:
    print("bench radio_latency_200 samples 0 (no latency lines in agents.log)")
else:
    q = lambda f: us[min(len(us) - 1, int(f * len(us)))]
    print(f"bench radio_latency_200 p50 {q(0.5):.0f} us")
    print(f"bench radio_latency_200 p99 {q(0.99):.0f} us")
    print(f"bench radio_latency_200 samples {len(us)}")
PY
}

faults() {  # the cost of an active fault timeline: 20 robots x 100,000 steps, lockstep
  local timeline='faults=[{at: 0, kind: loss, model: bursty, rate: 0.1, burst: 4}, {at: 0, kind: delay, steps: 3, jitter: 5}, {at: 0, kind: range, noise: 0.2}]'
  local plain=() faulty=()
  for r in $(seq "$repeat"); do
    "$bin/swarm" run --robots 20 --steps 100000 --seed "$r" --out "$out/fp-$r" --quiet >/dev/null
    "$bin/swarm" run --robots 20 --steps 100000 --seed "$r" --set "$timeline" --out "$out/ff-$r" --quiet >/dev/null
    plain+=("$(json "$out/fp-$r/summary.json" "j['world_wall_s']")")
    faulty+=("$(json "$out/ff-$r/summary.json" "j['world_wall_s']")")
  done
  local a b; a=$(printf '%s\n' "${plain[@]}" | median); b=$(printf '%s\n' "${faulty[@]}" | median)
  echo "bench faults_20x100000 no_fault_world_wall_s_median $a s (runs: ${plain[*]})"
  echo "bench faults_20x100000 bursty_loss_delay_range_noise_world_wall_s_median $b s (runs: ${faulty[*]})"
  echo "bench faults_20x100000 ratio $(python3 -c "print(round($b/$a, 2))")"
}

big() {  # 1,000 robots x 10,000 lockstep steps, one run
  local dir="$out/big"
  "$bin/swarm" run --robots 1000 --steps 10000 --out "$dir" --quiet >/dev/null || true
  echo "bench lockstep_1000x10000 launch_to_exit_s $(json "$dir/summary.json" "round(j['wall_s'],2)") s (start-up $(json "$dir/summary.json" "round(j['startup_s'],2)") s, status $(json "$dir/summary.json" "j['status']"))"
}

floor() {  # robots steps: swarm_floor (one process, no DDS) against swarm run, same seeds, interleaved
  local n=$1 steps=$2 fl=() st=() mon=() run=() world=() same=0
  for r in $(seq "$repeat"); do
    "$bin/swarm_floor" --robots "$n" --steps "$steps" --seed "$r" --out "$out/fl-$n-$r" >/dev/null
    "$bin/swarm" run --mode lockstep --robots "$n" --steps "$steps" --seed "$r" --out "$out/fr-$n-$r" --quiet >/dev/null
    fl+=("$(json "$out/fl-$n-$r/floor.json" "j['wall_s']")")
    st+=("$(json "$out/fl-$n-$r/floor.json" "j['stepping_wall_s']")")
    mon+=("$(json "$out/fl-$n-$r/floor.json" "j['monitor_s']")")
    run+=("$(json "$out/fr-$n-$r/summary.json" "round(j['wall_s'],3)")")
    world+=("$(json "$out/fr-$n-$r/summary.json" "round(j['world_wall_s'],3)")")
    cmp -s "$out/fl-$n-$r/poses.csv" "$out/fr-$n-$r/poses.csv" && cmp -s "$out/fl-$n-$r/metrics.csv" "$out/fr-$n-$r/metrics.csv" &&
      same=$((same + 1))
  done
  local f s a w
  f=$(printf '%s\n' "${fl[@]}" | median); s=$(printf '%s\n' "${st[@]}" | median)
  a=$(printf '%s\n' "${run[@]}" | median); w=$(printf '%s\n' "${world[@]}" | median)
  echo "bench floor_${n}x${steps} floor_wall_s_median $f s (runs: ${fl[*]}; stepping ${st[*]}; of which recording ${mon[*]})"
  echo "bench floor_${n}x${steps} swarm_run_wall_s_median $a s (launch to exit; runs: ${run[*]})"
  echo "bench floor_${n}x${steps} swarm_run_world_wall_s_median $w s (stepping phase; runs: ${world[*]})"
  echo "bench floor_${n}x${steps} ratio_run_wall_to_floor $(python3 -c "print(round($a/$f, 1))")"
  echo "bench floor_${n}x${steps} ratio_world_wall_to_floor_stepping $(python3 -c "print(round($w/$s, 1))")"
  echo "bench floor_${n}x${steps} records_identical $same/$repeat (poses.csv and metrics.csv)"
  check_against_readme "floor_${n}x${steps}" "$(python3 -c "print(round($a/$f, 2))")"
}

monitor() {  # the monitor's whole per-sample work at 100, 300 and 1,000 robots (medians of 5 placements)
  "$bin/sample_bench" 2>&1 | awk '/robots: median sample/ {print "bench monitor_sample_" $1 " median_ms " $5 " ms (sample_bench: every measure of one sample)"}'
}

case "$what" in
  quick) startup 20; floor 20 20000 ;;
  startup) startup 20; startup 100; REPEAT=1 startup 1000 ;;
  lockstep) lockstep 20 100000; lockstep 100 100000 ;;
  big) big ;;
  realtime) for n in $sizes; do realtime "$n"; done ;;
  latency) latency ;;
  faults) faults ;;
  floor) floor 20 100000; floor 100 100000 ;;
  monitor) monitor ;;
  all) startup 20; startup 100; REPEAT=1 startup 1000; lockstep 20 100000; lockstep 100 100000; big
       floor 20 100000; floor 100 100000; monitor; for n in $sizes; do realtime "$n"; done; latency ;;
  *) echo "usage: $0 [all|quick|startup|lockstep|big|floor|realtime|latency|monitor|faults] [BUILD_DIR]" >&2; exit 2 ;;
esac
