#!/usr/bin/env bash
# Benchmarks of the emulator. Not part of ctest. Prints one line per figure:
# "bench <name> <figure> <value> <unit>".
#
#   tests/bench/bench.sh [all|quick|anchors|startup|spawn|lockstep|big|floor|realtime|latency|monitor|faults] [BUILD_DIR]
#
# Every figure of ours is also printed as a ratio to an anchor measured in the
# same invocation on the same machine ("bench ... ratio_..."), since seconds
# from another machine (or from this one under other load) mean little:
#   anchor_bare_participant: a process with one bare Cyclone participant
#     configured as agents are (bare_participant.c): its start-up CPU and its
#     idle CPU per wall second;
#   anchor_ddsperf: ddsperf ping-pong on loopback, round trip (median) and the
#     pinging process's CPU per round trip, in the same star configuration
#     (pong at participant index 0, ping peering with it), /dev/cpu_dma_latency
#     held at 0 as `swarm run` holds it;
#   the floor: swarm_floor, the same cores in one process without DDS.
# quick (what .ci/run prints): the anchors, start-up at 20 agents, realtime
# agents' CPU at 20 agents, the floor at 20 x 20,000 steps; a ratio more than
# 1.5 times the README's ratio (the cell after its `name` in the Performance
# table) prints a WARNING line (figures are never a failure: this machine is
# shared and noisy). Medians over REPEAT runs (default 3); realtime sizes from
# SIZES (default "100 300 1000 2000"); spawn (the fork server against exec,
# interleaved pairs) at SPAWN_SIZES (default "20 100").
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
ratio() { python3 -c "import sys; a, b = float(sys.argv[1]), float(sys.argv[2]); print(round(a / b, 2) if b > 0 else 'nan')" "$1" "$2"; }

# The README's value of a figure: the number in the cell after the one that
# names it in backticks (a row of the performance table), or nothing.
readme_value() {
  grep -F "\`$1\`" "$root/README.md" 2>/dev/null | head -1 |
    awk -F'|' '{for (i = 1; i < NF; i++) if (index($i, "`'"$1"'`")) {print $(i + 1); exit}}' |
    grep -oE '[0-9]+(\.[0-9]+)?' | head -1 || true
}

# Prints a warning when the ratio `value` is more than 1.5 times the README's ratio `key`.
# Only ratios to anchors of the same run are compared: never seconds.
check_against_readme() {  # key value
  local ref; ref=$(readme_value "$1")
  [ -z "$ref" ] && return 0
  if python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) > 1.5 * float(sys.argv[2]) else 1)" "$2" "$ref"; then
    echo "WARNING: bench $1 = $2 is more than 1.5 times the README's ratio $ref (a regression, or a very busy machine)"
  fi
}

# The anchors, once per invocation: A_STARTUP_MS, A_IDLE_MS_S (bare participant), A_RTT_US, A_RTT_CPU_US (ddsperf).
A_STARTUP_MS="" A_IDLE_MS_S="" A_RTT_US="" A_RTT_CPU_US=""
anchors() {
  [ -n "$A_RTT_US" ] && return 0
  local runs=$((repeat < 5 ? 5 : repeat))
  "$bin/bare_participant" --runs "$runs" --idle-s 1.5 > "$out/bare.txt"
  sed 's/^bare_participant /bench anchor_bare_participant /' "$out/bare.txt"
  A_STARTUP_MS=$(awk '$2 == "startup_cpu_ms" {print $3}' "$out/bare.txt")
  A_IDLE_MS_S=$(awk '$2 == "idle_cpu_ms_per_s" {print $3}' "$out/bare.txt")
  python3 - "${DDSPERF_S:-5}" > "$out/ddsperf.txt" <<'PY'
import fcntl, os, re, resource, statistics, struct, subprocess, sys, tempfile
dur = int(sys.argv[1])
# A DDS domain of our own: the launcher's lock files, from the top of the safe range down.
for d in range(101, 0, -1):
    lock = open(f"/tmp/swarm-dds-domain-{d}.lock", "a")
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        break
    except OSError:
        lock.close()
def xml(index, peers):
    return ('<CycloneDDS xmlns="https://cdds.io/config"><Domain id="any"><General><Interfaces>'
            '<NetworkInterface address="127.0.0.1"/></Interfaces><AllowMulticast>false</AllowMulticast></General>'
            f'<Discovery><ParticipantIndex>{index}</ParticipantIndex><Peers>{peers}</Peers></Discovery>'
            '</Domain></CycloneDDS>')
port = 7400 + 250 * d + 10
hold = None
try:  # as swarm run does: idle cores poll instead of halting
    hold = open("/dev/cpu_dma_latency", "wb", buffering=0)
    hold.write(struct.pack("i", 0))
except OSError:
    hold = None
pong = subprocess.Popen(["ddsperf", "-i", str(d), "-D", str(dur + 3), "pong"], stdout=subprocess.DEVNULL,
                        stderr=subprocess.DEVNULL, env=dict(os.environ, CYCLONEDDS_URI=xml(0, "")))
before = resource.getrusage(resource.RUSAGE_CHILDREN)
ping = subprocess.run(["ddsperf", "-i", str(d), "-D", str(dur), "ping"], capture_output=True, text=True,
                      env=dict(os.environ, CYCLONEDDS_URI=xml("none", f'<Peer address="127.0.0.1:{port}"/>')))
after = resource.getrusage(resource.RUSAGE_CHILDREN)
pong.terminate()
pong.wait()
p50, count = [], 0
for line in ping.stdout.splitlines():
    m = re.search(r" 50% ([0-9.]+)us .* cnt ([0-9]+)", line)
    if m:
        p50.append(float(m.group(1)))
        count += int(m.group(2))
if not p50:
    print("bench anchor_ddsperf failed (no round trips)")
    sys.exit(0)
cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
print(f"bench anchor_ddsperf round_trip_us_median {statistics.median(p50):.1f} us "
      f"(median of {len(p50)} one-second medians; {count} round trips; cpu_dma_latency {'held' if hold else 'not held'})")
print(f"bench anchor_ddsperf ping_cpu_per_round_trip_us {cpu / count * 1e6:.1f} us (the pinging process, start-up included)")
PY
  cat "$out/ddsperf.txt"
  A_RTT_US=$(awk '$3 == "round_trip_us_median" {print $4}' "$out/ddsperf.txt")
  A_RTT_CPU_US=$(awk '$3 == "ping_cpu_per_round_trip_us" {print $4}' "$out/ddsperf.txt")
  [ -n "$A_RTT_US" ] || A_RTT_US=nan
}

startup() {  # robots: launch to first step, and the agents' CPU to it, median of REPEAT runs of 100 steps
  local n=$1 figs=() cpu=()
  anchors
  for r in $(seq "${REPEAT:-$repeat}"); do  # REPEAT=1 startup 1000: one run
    "$bin/swarm" run --robots "$n" --steps 100 --seed "$r" --out "$out/su-$n-$r" --quiet >/dev/null
    figs+=("$(json "$out/su-$n-$r/summary.json" "round(j['startup_s'], 3)")")
    cpu+=("$(json "$out/su-$n-$r/summary.json" "round(j['agent_cpu']['startup_s_per_agent'] * 1e3, 2)")")
  done
  local med; med=$(printf '%s\n' "${figs[@]}" | median)
  local c; c=$(printf '%s\n' "${cpu[@]}" | median)
  echo "bench startup_$n startup_s_median $med s (runs: ${figs[*]})"
  echo "bench startup_$n agent_startup_cpu_ms_median $c ms per agent, launch to the first step (runs: ${cpu[*]})"
  local q; q=$(ratio "$c" "$A_STARTUP_MS")
  echo "bench startup_$n ratio_agent_startup_cpu_to_bare_participant $q"
  check_against_readme "startup_cpu_ratio_$n" "$q"
}

# Start-up with the agents' fork server against one exec per agent (swarm run --agent-spawn fork / exec):
# REPEAT pairs of runs, interleaved (which goes first alternates), medians and their ratios.
spawn_ab() {  # robots
  local n=$1 fs=() es=() fc=() ec=()
  anchors
  for r in $(seq "$repeat"); do
    local order="fork exec"
    [ $((r % 2)) -eq 0 ] && order="exec fork"
    for m in $order; do
      "$bin/swarm" run --robots "$n" --steps 100 --seed "$r" --agent-spawn "$m" --out "$out/sp-$n-$m-$r" --quiet >/dev/null
    done
    fs+=("$(json "$out/sp-$n-fork-$r/summary.json" "round(j['startup_s'], 3)")")
    es+=("$(json "$out/sp-$n-exec-$r/summary.json" "round(j['startup_s'], 3)")")
    fc+=("$(json "$out/sp-$n-fork-$r/summary.json" "round(j['agent_cpu']['startup_s_per_agent'] * 1e3, 2)")")
    ec+=("$(json "$out/sp-$n-exec-$r/summary.json" "round(j['agent_cpu']['startup_s_per_agent'] * 1e3, 2)")")
  done
  local f e a b
  f=$(printf '%s\n' "${fs[@]}" | median); e=$(printf '%s\n' "${es[@]}" | median)
  a=$(printf '%s\n' "${fc[@]}" | median); b=$(printf '%s\n' "${ec[@]}" | median)
  echo "bench spawn_$n ratio_fork_to_exec_startup_s $(ratio "$f" "$e") (fork $f s, runs: ${fs[*]}; exec $e s, runs: ${es[*]})"
  echo "bench spawn_$n ratio_fork_to_exec_agent_startup_cpu $(ratio "$a" "$b") (fork $a ms, runs: ${fc[*]}; exec $b ms, runs: ${ec[*]})"
  echo "bench spawn_$n ratio_fork_agent_startup_cpu_to_bare_participant $(ratio "$a" "$A_STARTUP_MS")"
  echo "bench spawn_$n ratio_exec_agent_startup_cpu_to_bare_participant $(ratio "$b" "$A_STARTUP_MS")"
}

# Realtime agents' CPU per agent per wall second of stepping, against a bare participant's idle CPU.
rtcpu() {  # robots
  local n=$1 steps=${RTCPU_STEPS:-300} cpu=()
  anchors
  for r in $(seq "$repeat"); do
    "$bin/swarm" run --robots "$n" --steps "$steps" --seed "$r" --mode realtime --set step_ms=10 --out "$out/rc-$n-$r" --quiet >/dev/null
    cpu+=("$(json "$out/rc-$n-$r/summary.json" "round(j['agent_cpu']['stepping_s_per_agent_per_s'] * 1e3, 3)")")
  done
  local c; c=$(printf '%s\n' "${cpu[@]}" | median)
  echo "bench realtime_cpu_$n agent_cpu_ms_per_s_median $c ms per agent per wall second of stepping ($steps steps of 10 ms; runs: ${cpu[*]})"
  local q; q=$(ratio "$c" "$A_IDLE_MS_S")
  echo "bench realtime_cpu_$n ratio_agent_cpu_per_s_to_bare_participant_idle $q"
  check_against_readme "realtime_agent_cpu_ratio_$n" "$q"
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
  local pa; pa=$(json "$s" "round(j.get('agent_cpu', {}).get('stepping_s_per_agent_per_s', 0) * 1e3, 3)")
  echo "bench realtime_$n agent_cpu_ms_per_s $pa ms per agent per wall second of stepping"
  anchors
  echo "bench realtime_$n ratio_agent_cpu_per_s_to_bare_participant_idle $(ratio "$pa" "$A_IDLE_MS_S")"
  echo "bench realtime_$n agent_startup_cpu_ms $(json "$s" "round(j.get('agent_cpu', {}).get('startup_s_per_agent', 0) * 1e3, 2)") ms per agent (ratio to a bare participant $(ratio "$(json "$s" "j.get('agent_cpu', {}).get('startup_s_per_agent', 0) * 1e3")" "$A_STARTUP_MS"))"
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
  local n=$1 steps=$2 fl=() st=() mon=() run=() world=() wake=() wakes=() same=0
  anchors
  for r in $(seq "$repeat"); do
    "$bin/swarm_floor" --robots "$n" --steps "$steps" --seed "$r" --out "$out/fl-$n-$r" >/dev/null
    "$bin/swarm" run --mode lockstep --robots "$n" --steps "$steps" --seed "$r" --out "$out/fr-$n-$r" --quiet >/dev/null
    fl+=("$(json "$out/fl-$n-$r/floor.json" "j['wall_s']")")
    st+=("$(json "$out/fl-$n-$r/floor.json" "j['stepping_wall_s']")")
    mon+=("$(json "$out/fl-$n-$r/floor.json" "j['monitor_s']")")
    run+=("$(json "$out/fr-$n-$r/summary.json" "round(j['wall_s'],3)")")
    world+=("$(json "$out/fr-$n-$r/summary.json" "round(j['world_wall_s'],3)")")
    wake+=("$(json "$out/fr-$n-$r/summary.json" "round(j['world_cpu_per_wake_us'],1)")")
    wakes+=("$(json "$out/fr-$n-$r/summary.json" "int(j['agent_wakes'])")")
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
  local k; k=$(printf '%s\n' "${wake[@]}" | median)
  echo "bench floor_${n}x${steps} world_cpu_per_wake_us_median $k us (world stepping CPU / agents woken; runs: ${wake[*]}; wakes: ${wakes[*]})"
  echo "bench floor_${n}x${steps} ratio_world_cpu_per_wake_to_round_trip $(ratio "$k" "$A_RTT_US") (to the ddsperf ping's CPU per round trip: $(ratio "$k" "$A_RTT_CPU_US"))"
  check_against_readme "floor_ratio_${n}x${steps}" "$(ratio "$a" "$f")"
  check_against_readme "wake_ratio_${n}x${steps}" "$(ratio "$k" "$A_RTT_US")"
}

monitor() {  # the monitor's whole per-sample work at 100, 300 and 1,000 robots (medians of 5 placements)
  "$bin/sample_bench" 2>&1 | awk '/robots: median sample/ {print "bench monitor_sample_" $1 " median_ms " $5 " ms (sample_bench: every measure of one sample)"}'
}

case "$what" in
  quick) anchors; startup 20; rtcpu 20; floor 20 20000 ;;
  anchors) anchors ;;
  startup) startup 20; startup 100; REPEAT=1 startup 1000 ;;
  lockstep) lockstep 20 100000; lockstep 100 100000 ;;
  big) big ;;
  realtime) for n in $sizes; do realtime "$n"; done ;;
  latency) latency ;;
  faults) faults ;;
  floor) floor 20 100000; floor 100 100000 ;;
  spawn) for n in ${SPAWN_SIZES:-20 100}; do spawn_ab "$n"; done ;;
  monitor) monitor ;;
  all) anchors; startup 20; rtcpu 20; startup 100; REPEAT=1 startup 1000; spawn_ab 20; spawn_ab 100; lockstep 20 100000; lockstep 100 100000; big
       floor 20 100000; floor 100 100000; monitor; for n in $sizes; do realtime "$n"; done; latency ;;
  *) echo "usage: $0 [all|quick|anchors|startup|spawn|lockstep|big|floor|realtime|latency|monitor|faults] [BUILD_DIR]" >&2; exit 2 ;;
esac
