#!/usr/bin/env bash
# `swarm run --hosts` over real SSH between network namespaces on one machine:
# a world host (10.77.0.1 on a bridge) and two agent hosts (10.77.0.2, 10.77.0.3)
# that each run an OpenSSH server started by this script (its own config, a
# throw-away host key and a test user key made here, a port picked here; the
# machine's own sshd is not used). From the world's namespace:
#   a. `swarm run --hosts` gives metrics.csv and poses.csv byte-identical to the
#      same run in one namespace; each host's log is fetched to logs/agents-<host>.log;
#   b. Ctrl-C (SIGINT to the launcher) mid-run leaves no process in any namespace
#      (the time it takes is printed);
#   c. the launcher killed (SIGKILL) mid-run: every remote agent stops too;
#   d. with one host's sshd down: one line naming that host, exit 1, nothing running;
#   e. the same with --allow-missing: that host's robots lost at step 0, the run completes;
#   g. a realtime run records each host's clock offset (host_clock_offset rows in events.csv);
#   f. (a figure, only with NETNS_HOSTS_CHECKS="... f") start-up of 20 robots over the three namespaces.
# Usage (as root): deploy/netns/netns_hosts.sh BIN_DIR [WORK_DIR]
# Exit 0 passed, 1 failed, 77 skipped (not root, no namespaces, no sshd).
set -u

BIN=${1:?usage: netns_hosts.sh BIN_DIR [WORK_DIR]}
BIN=$(cd "$BIN" && pwd) || { echo "netns_hosts: no such folder: $1" >&2; exit 1; }
ROBOTS=10
STEPS=30000
SEED=11
PREFIX=swnh
TAG=$PREFIX-$$
NSW=$TAG-w   # world host 10.77.0.1 (bridge)
NSA=$TAG-a   # agent host 10.77.0.2
NSB=$TAG-b   # agent host 10.77.0.3
SSHD=/usr/sbin/sshd
# NETNS_HOSTS_CHECKS: the checks to run (default a b c d e g; f is a measurement, on request).
CHECKS=" ${NETNS_HOSTS_CHECKS:-a b c d e g} "
want() { [[ "$CHECKS" == *" $1 "* ]]; }

skip() { echo "netns_hosts: skipped: $*"; exit 77; }
fail() { echo "netns_hosts: FAIL: $*" >&2; exit 1; }
say() { echo "netns_hosts: $*"; }

[ "$(id -u)" -eq 0 ] || skip "needs root (network namespaces, an sshd per namespace)"
command -v ip >/dev/null || skip "no ip command (iproute2)"
command -v nsenter >/dev/null || skip "no nsenter command (util-linux)"
[ -x "$SSHD" ] || skip "no $SSHD (Debian package openssh-server)"
command -v ssh >/dev/null && command -v ssh-keygen >/dev/null || skip "no ssh / ssh-keygen (openssh-client)"
command -v python3 >/dev/null || skip "no python3 (reads summary.json, picks ports)"
for exe in swarm world_server monitor robot_agent; do
  [ -x "$BIN/$exe" ] || fail "$BIN/$exe is missing: build it first"
done

PIDS=()
cleanup() {
  local p
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null; done
  sleep 0.2
  for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null; done
  for ns in "$NSW" "$NSA" "$NSB"; do ip netns del "$ns" 2>/dev/null; done
  [ -n "${OWN_WORK:-}" ] && rm -rf "$WORK"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Namespaces an earlier, killed invocation left behind (its PID is gone).
for ns in $(ip netns list 2>/dev/null | awk '{print $1}' | grep "^$PREFIX-[0-9]*-[wab]$"); do
  pid=${ns#$PREFIX-}; pid=${pid%-*}
  kill -0 "$pid" 2>/dev/null || ip netns del "$ns" 2>/dev/null
done

ip netns add "$NSW" 2>/dev/null || skip "cannot create network namespaces"
ip netns add "$NSA" && ip netns add "$NSB" || fail "cannot create the agent namespaces"
# A process holds each namespace and every command enters it through that
# process (see netns_run.sh: a name under /run/netns was seen to vanish mid-run).
declare -A HOLD
for ns in "$NSW" "$NSA" "$NSB"; do
  ip netns exec "$ns" sleep 100000 &
  HOLD[$ns]=$!
  PIDS+=("${HOLD[$ns]}")
done
nsnet() { echo "/proc/${HOLD[$1]}/ns/net"; }
inns() {  # inns NAMESPACE COMMAND...: COMMAND in that network namespace
  local ns=$1
  shift
  nsenter --net="$(nsnet "$ns")" -- "$@"
}
for ns in "$NSW" "$NSA" "$NSB"; do
  for _ in $(seq 50); do [ -e "$(nsnet "$ns")" ] && inns "$ns" true 2>/dev/null && break; sleep 0.05; done
  inns "$ns" true || fail "cannot enter namespace $ns"
done

net() {
  inns "$NSW" ip link set lo up &&
    inns "$NSW" ip link add br0 type bridge &&
    inns "$NSW" ip addr add 10.77.0.1/24 dev br0 &&
    inns "$NSW" ip link set br0 up || return 1
  local ns n=2
  for ns in "$NSA" "$NSB"; do
    inns "$NSW" ip link add "v$n" type veth peer name eth0 netns "${HOLD[$ns]}" &&
      inns "$NSW" ip link set "v$n" master br0 &&
      inns "$NSW" ip link set "v$n" up &&
      inns "$ns" ip link set lo up &&
      inns "$ns" ip addr add "10.77.0.$n/24" dev eth0 &&
      inns "$ns" ip link set eth0 up || return 1
    n=$((n + 1))
  done
}
net || skip "cannot build the bridge and veth links (no bridge or veth support?)"
for n in 2 3; do
  ok=0
  for _ in $(seq 50); do
    inns "$NSW" bridge link show dev "v$n" 2>/dev/null | grep -q 'state forwarding' && { ok=1; break; }
    sleep 0.1
  done
  [ $ok -eq 1 ] || fail "the link to 10.77.0.$n does not come up in the world namespace"
done

if [ $# -ge 2 ]; then
  WORK=$2
  mkdir -p "$WORK" || fail "cannot create $WORK"
  rm -rf "${WORK:?}"/*
else
  WORK=$(mktemp -d /tmp/swarm-netns-hosts.XXXXXX) || fail "mktemp"
  OWN_WORK=1
fi
WORK=$(cd "$WORK" && pwd)

# --- SSH: keys made here, one sshd per agent namespace on a port picked there.
K=$WORK/ssh
mkdir -p "$K" && chmod 700 "$K"
ssh-keygen -q -t ed25519 -N '' -C swarm-test-host -f "$K/host_key" || fail "ssh-keygen (host key)"
ssh-keygen -q -t ed25519 -N '' -C swarm-test-user -f "$K/id" || fail "ssh-keygen (user key)"
cp "$K/id.pub" "$K/authorized_keys"
# sshd refuses to start without its privilege separation folder (Debian makes it when the service starts).
[ -d /run/sshd ] || mkdir -p -m 0755 /run/sshd || skip "cannot create /run/sshd for sshd"
cat >"$K/sshd_config" <<EOF
HostKey $K/host_key
AuthorizedKeysFile $K/authorized_keys
PermitRootLogin prohibit-password
PubkeyAuthentication yes
PasswordAuthentication no
KbdInteractiveAuthentication no
UsePAM no
StrictModes no
PrintMotd no
AcceptEnv none
EOF
free_port() {  # free_port NAMESPACE ADDR: a TCP port free there, the OS's choice
  inns "$1" python3 -c 'import socket,sys; s=socket.socket(); s.bind((sys.argv[1], 0)); print(s.getsockname()[1])' "$2"
}
declare -A SSHD_PID PORT
: >"$K/known_hosts"
: >"$K/ssh_config"
start_sshd() {  # start_sshd NAMESPACE ADDR NAME
  local ns=$1 addr=$2 name=$3
  [ -n "${PORT[$name]:-}" ] || PORT[$name]=$(free_port "$ns" "$addr") || fail "cannot pick a port in $ns"
  # nsenter execs sshd: $! is the listener itself.
  nsenter --net="$(nsnet "$ns")" -- "$SSHD" -D -e -f "$K/sshd_config" -o "ListenAddress=$addr:${PORT[$name]}" -o "PidFile=$K/sshd-$name.pid" \
    >>"$WORK/sshd-$name.log" 2>&1 &
  SSHD_PID[$name]=$!
  PIDS+=("${SSHD_PID[$name]}")
  for _ in $(seq 100); do
    inns "$NSW" bash -c "exec 3<>/dev/tcp/$addr/${PORT[$name]}" 2>/dev/null && return 0
    kill -0 "${SSHD_PID[$name]}" 2>/dev/null || break
    sleep 0.05
  done
  skip "sshd cannot run in a network namespace here: $(tail -n 2 "$WORK/sshd-$name.log" | tr '\n' ' ')"
}
stop_sshd() {  # stop_sshd NAME
  kill -TERM "${SSHD_PID[$1]}" 2>/dev/null
  wait "${SSHD_PID[$1]}" 2>/dev/null
}
start_sshd "$NSA" 10.77.0.2 a
start_sshd "$NSB" 10.77.0.3 b
for h in a b; do
  addr=10.77.0.$([ $h = a ] && echo 2 || echo 3)
  echo "[$addr]:${PORT[$h]} $(cut -d' ' -f1,2 "$K/host_key.pub")" >>"$K/known_hosts"
  cat >>"$K/ssh_config" <<EOF
Host host$h
  HostName $addr
  Port ${PORT[$h]}
  User root
  IdentityFile $K/id
  IdentitiesOnly yes
  UserKnownHostsFile $K/known_hosts
  StrictHostKeyChecking yes
EOF
done
inns "$NSW" ssh -F "$K/ssh_config" -o BatchMode=yes hosta true || fail "ssh to host a does not work: $(tail -n 2 "$WORK/sshd-a.log" | tr '\n' ' ')"
cat >"$WORK/hosts.yaml" <<EOF
ssh_config: ssh/ssh_config
world: {address: 10.77.0.1}
hosts:
  - {name: a, address: 10.77.0.2, ssh: hosta, dir: $WORK/remote-a}
  - {name: b, address: 10.77.0.3, ssh: hostb, dir: $WORK/remote-b}
EOF
say "namespaces $NSW (10.77.0.1), $NSA (10.77.0.2, sshd port ${PORT[a]}), $NSB (10.77.0.3, sshd port ${PORT[b]}); runs in $WORK"

json() {  # json FILE KEY: a top-level value of a JSON file (numbers to 2 decimals)
  python3 -c 'import json,sys; v=json.load(open(sys.argv[1])).get(sys.argv[2]); print("" if v is None else round(v, 2) if isinstance(v, float) else v)' "$1" "$2" 2>/dev/null
}
now() { date +%s.%N; }
# Processes in the three namespaces other than their holders and the sshd
# listeners: "PID:command line|" each (one scan of /proc, in one process).
all_strays() {
  python3 - "$(readlink "$(nsnet "$NSW")")" "$(readlink "$(nsnet "$NSA")")" "$(readlink "$(nsnet "$NSB")")" \
    "${HOLD[$NSW]} ${HOLD[$NSA]} ${HOLD[$NSB]} ${SSHD_PID[a]:-x} ${SSHD_PID[b]:-x}" <<'PY'
import os, sys
nets, keep = set(sys.argv[1:4]), set(sys.argv[4].split())
out = []
for p in os.listdir("/proc"):
    if not p.isdigit() or p in keep:
        continue
    try:
        if os.readlink("/proc/%s/ns/net" % p) not in nets:
            continue
        cmd = open("/proc/%s/cmdline" % p, "rb").read().replace(b"\0", b" ").decode(errors="replace")[:60]
    except OSError:
        continue
    out.append("%s:%s|" % (p, cmd))
print(" ".join(out))
PY
}
wait_no_strays() {  # wait_no_strays SECONDS: 0 once no namespace holds a stray process
  local until
  until=$(awk -v t="$(now)" -v d="$1" 'BEGIN {printf "%.3f", t + d}')
  while awk -v t="$(now)" -v u="$until" 'BEGIN {exit !(t < u)}'; do
    [ -z "$(all_strays)" ] && return 0
    sleep 0.02
  done
  return 1
}
same_records() {  # same_records DIR REFERENCE_DIR WHAT
  local f
  for f in metrics.csv poses.csv; do
    [ -s "$1/$f" ] || fail "$3: $1/$f is missing or empty"
    cmp -s "$1/$f" "$2/$f" || fail "$3: $1/$f differs from the local run's $2/$f"
  done
}
# A 5 s lease: on a crowded machine a starved agent in another namespace is not taken for lost.
SCEN=(--robots $ROBOTS --seed $SEED --quiet --lease 5)
hosts_run() {  # hosts_run NAME [swarm run options...]: in the foreground, exit code in RC
  local name=$1
  shift
  timeout -k 5 120 nsenter --net="$(nsnet "$NSW")" -- "$BIN/swarm" run "${SCEN[@]}" --out "$WORK/$name" \
    --hosts "$WORK/hosts.yaml" "$@" >"$WORK/$name.out" 2>"$WORK/$name.err"
  RC=$?
}
wait_step() {  # wait_step DIR STEP: 0 once the run's progress passes STEP (60 s at most)
  local step=0
  for _ in $(seq 3000); do
    read -r step _ 2>/dev/null <"$1/progress" && [ "${step:-0}" -gt "$2" ] && return 0
    sleep 0.02
  done
  return 1
}

# --- The reference: the same scenario and seed, every process in the world's namespace.
timeout -k 5 90 nsenter --net="$(nsnet "$NSW")" -- "$BIN/swarm" run "${SCEN[@]}" --steps $STEPS --out "$WORK/local" \
  >"$WORK/local.out" 2>&1 || fail "the local reference run failed: $(tail -n 3 "$WORK/local.out" | tr '\n' ' ')"

# --- a. One command over SSH equals the local run.
if want a; then
hosts_run split --steps $STEPS
[ $RC -eq 0 ] || fail "a: swarm run --hosts exited $RC: $(tail -n 3 "$WORK/split.err" | tr '\n' ' ')"
[ "$(json "$WORK/split/summary.json" status)" = completed ] || fail "a: status $(json "$WORK/split/summary.json" status)"
same_records "$WORK/split" "$WORK/local" "a (--hosts run)"
for h in a b; do
  grep -q "swarm agents: 5 agents" "$WORK/split/logs/agents-$h.log" 2>/dev/null ||
    fail "a: host $h's log $WORK/split/logs/agents-$h.log lacks swarm agents' lines"
  grep -q "swarm agents: 5 of 5 agents exited cleanly, 0 early;" "$WORK/split/logs/agents-$h.log" ||
    fail "a: host $h's agents did not all exit cleanly: $(tr '\n' ' ' <"$WORK/split/logs/agents-$h.log")"
done
[ -d "$WORK/remote-a/split/security" ] || fail "a: host a's copy has no credentials (security on by default)"
ls "$WORK/remote-a/split/security" | grep -q 'robot-9\.' && fail "a: host a got robot 9's credentials (host b's robot)"
grep -q "SHA-256\|--version" "$WORK/split.err" || fail "a: the launcher did not say how it compared the builds: $(cat "$WORK/split.err")"
wait_no_strays 10 || fail "a: processes left after the run: $(all_strays)"
say "a. passed: swarm run --hosts (robots 0-4 on a, 5-9 on b) equals the local run; logs fetched; $(grep -o 'build compared by [^,]*' "$WORK/split.err")"
fi


# --- b. Ctrl-C mid-run: nothing left anywhere.
if want b; then
nsenter --net="$(nsnet "$NSW")" -- "$BIN/swarm" run "${SCEN[@]}" --steps 5000000 --out "$WORK/int" \
  --hosts "$WORK/hosts.yaml" >"$WORK/int.out" 2>"$WORK/int.err" &
LP=$!
PIDS+=($LP)
wait_step "$WORK/int" 2000 || fail "b: the run never reached step 2000: $(tail -n 3 "$WORK/int.err" | tr '\n' ' ')"
T0=$(now)
kill -INT $LP
wait_no_strays 60 || fail "b: 60 s after Ctrl-C processes are left: $(all_strays)"
T1=$(now)
wait $LP
RC=$?
[ $RC -eq 130 ] || fail "b: the interrupted launcher exited $RC, not 130: $(tail -n 3 "$WORK/int.err" | tr '\n' ' ')"
[ "$(json "$WORK/int/summary.json" status)" = interrupted ] || fail "b: status $(json "$WORK/int/summary.json" status)"
[ -s "$WORK/int/logs/agents-a.log" ] && [ -s "$WORK/int/logs/agents-b.log" ] || fail "b: the hosts' logs were not fetched"
T_INT=$(awk -v a="$T0" -v b="$T1" 'BEGIN {printf "%.2f", b - a}')
say "b. passed: Ctrl-C at step > 2000: no process left in any namespace after $T_INT s, exit 130"
fi


# --- c. The launcher killed: the remote agents stop with their SSH sessions.
if want c; then
nsenter --net="$(nsnet "$NSW")" -- "$BIN/swarm" run "${SCEN[@]}" --steps 5000000 --out "$WORK/killed" \
  --hosts "$WORK/hosts.yaml" >"$WORK/killed.out" 2>"$WORK/killed.err" &
LP=$!
PIDS+=($LP)
wait_step "$WORK/killed" 2000 || fail "c: the run never reached step 2000: $(tail -n 3 "$WORK/killed.err" | tr '\n' ' ')"
T0=$(now)
kill -KILL $LP
wait $LP 2>/dev/null
wait_no_strays 60 || fail "c: 60 s after the launcher's death processes are left: $(all_strays)"
T1=$(now)
say "c. passed: launcher killed (SIGKILL) mid-run: no process left in any namespace after $(awk -v a="$T0" -v b="$T1" 'BEGIN {printf "%.2f", b - a}') s"
fi


# --- d. Host b's sshd down: one line, exit 1, nothing running.
if want d; then
stop_sshd b
hosts_run down --steps $STEPS
[ $RC -eq 1 ] || fail "d: exit $RC, not 1: $(cat "$WORK/down.err")"
[ "$(wc -l <"$WORK/down.err")" -eq 1 ] || fail "d: not one line: $(cat "$WORK/down.err")"
grep -q "host b (hostb)" "$WORK/down.err" || fail "d: the line does not name host b: $(cat "$WORK/down.err")"
wait_no_strays 5 || fail "d: processes left: $(all_strays)"
[ -e "$WORK/down/metrics.csv" ] && fail "d: a run was started (metrics.csv)"
say "d. passed: sshd of b down: '$(cat "$WORK/down.err")', exit 1, nothing running"
fi


# --- e. The same with --allow-missing: b's robots lost at step 0, the run completes.
if want e; then
hosts_run missing --steps $STEPS --allow-missing
[ $RC -eq 0 ] || fail "e: exit $RC: $(tail -n 3 "$WORK/missing.err" | tr '\n' ' ')"
[ "$(json "$WORK/missing/summary.json" status)" = completed ] || fail "e: status $(json "$WORK/missing/summary.json" status)"
LOST=$(awk -F, '$2 == "robot_lost" && $1 == 0 {print $3}' "$WORK/missing/events.csv" | sort -n | tr '\n' ' ')
[ "$LOST" = "5 6 7 8 9 " ] || fail "e: robots lost at step 0: '$LOST', expected host b's 5-9"
[ "$(json "$WORK/missing/summary.json" alive)" = 5 ] || fail "e: alive $(json "$WORK/missing/summary.json" alive), not 5"
LAST=$(tail -n1 "$WORK/missing/metrics.csv" | cut -d, -f1)
[ "$LAST" = $STEPS ] || fail "e: metrics.csv ends at step $LAST, not $STEPS"
wait_no_strays 10 || fail "e: processes left: $(all_strays)"
say "e. passed: --allow-missing with b down: robots 5-9 lost at step 0, robots 0-4 ran to step $STEPS"
start_sshd "$NSB" 10.77.0.3 b
fi


# --- g. Realtime: each host's clock offset in events.csv.
if want g; then
hosts_run realtime --steps 2000 --mode realtime --set time_scale=10
[ $RC -eq 0 ] || fail "g: the realtime run exited $RC: $(tail -n 3 "$WORK/realtime.err" | tr '\n' ' ')"
OFFS=$(grep -c ',host_clock_offset,' "$WORK/realtime/events.csv")
[ "$OFFS" = 2 ] || fail "g: $OFFS host_clock_offset rows in events.csv, not 2"
say "g. passed: realtime run: $(grep ',host_clock_offset,' "$WORK/realtime/events.csv" | cut -d'"' -f2 | tr '\n' ';')"
fi

# --- f. A figure: start-up of 20 robots over the three namespaces (launch until the world's first step).
if want f; then
START=()
for i in 1 2 3; do
  T0=$(now)
  nsenter --net="$(nsnet "$NSW")" -- "$BIN/swarm" run --robots 20 --seed $SEED --quiet --steps 20000 --out "$WORK/twenty$i" \
    --hosts "$WORK/hosts.yaml" >"$WORK/twenty$i.out" 2>"$WORK/twenty$i.err" &
  LP=$!
  PIDS+=($LP)
  wait_step "$WORK/twenty$i" -1 || fail "f: the 20-robot run never started: $(tail -n 3 "$WORK/twenty$i.err" | tr '\n' ' ')"
  T1=$(now)
  wait $LP || fail "f: the 20-robot run exited $?: $(tail -n 3 "$WORK/twenty$i.err" | tr '\n' ' ')"
  START+=("$(awk -v a="$T0" -v b="$T1" 'BEGIN {printf "%.2f", b - a}')")
done
say "f. 20 robots (10 per agent host, security on): launch to the first step ${START[*]} s (3 runs); world start-up $(json "$WORK/twenty3/summary.json" startup_s) s"
fi

say "passed"
