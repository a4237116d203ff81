# A real Slurm cluster on this machine, for the tests (sourced by the test
# scripts of this folder): munged, slurmctld and one slurmd per node, from
# Debian's packages (slurm-wlm, munge), with their own configuration, key,
# sockets, spool and state folders under the test's work folder. Each node is
# a network, UTS and mount namespace of its own (its own host name, address
# and /etc/hosts; the machine's /etc/hosts and /etc/slurm are never touched):
# node1 (10.79.0.1 on a bridge) runs slurmctld and its slurmd, node2.. slurmd
# only (10.79.0.K on veth pairs into the bridge). Ports are the standard
# ones, inside the private namespaces, so nothing on the machine can take them.
#
#   cluster_up N WORK      start it (exit 77 through skip() when it cannot)
#   on NODE CMD...         CMD on a node (its namespaces, SLURM_CONF set)
#   cluster_down           stop everything (every process in the nodes' namespaces), remove the namespaces
#   strays                 the PIDs of processes in the nodes' namespaces, less the harness's own daemons and holders
#
# The caller defines skip() and fail() and calls cluster_down from its EXIT trap.

SLURM_NODES=()
declare -A SLURM_HOLD
SLURM_DAEMONS=()
SLURM_WORK=""
SLURM_TAG=swsl-$$

# Kill only our own children: PIDs wrap on a busy machine.
# A live child of this script (a zombie, disowned and not yet reaped, is not live).
slurm_ours() {
  local st
  st=$(sed 's/.*) //' "/proc/$1/stat" 2>/dev/null | cut -d' ' -f1,2)
  [ "${st#* }" = "$$" ] && [ "${st%% *}" != Z ]
}

on() {  # on NODE CMD...
  local n=$1
  shift
  SLURM_CONF="$SLURM_WORK/etc/slurm.conf" nsenter -t "${SLURM_HOLD[$n]}" -n -u -m -- "$@"
}

# Every PID whose network namespace is one of the nodes'.
slurm_ns_pids() {
  local want="" n p
  for n in "${SLURM_NODES[@]}"; do want+=" $(readlink "/proc/${SLURM_HOLD[$n]}/ns/net" 2>/dev/null)"; done
  for p in /proc/[0-9]*; do
    p=${p#/proc/}
    local ns
    ns=$(readlink "/proc/$p/ns/net" 2>/dev/null) || continue
    [[ " $want " == *" $ns "* ]] && echo "$p"
  done
}

strays() {
  local keep=" ${SLURM_DAEMONS[*]} " n p
  for n in "${SLURM_NODES[@]}"; do keep+=" ${SLURM_HOLD[$n]} "; done
  for p in $(slurm_ns_pids); do
    [[ "$keep" == *" $p "* ]] && continue
    # the daemons' own helpers and this harness's nsenter
    case "$(cat /proc/$p/comm 2>/dev/null)" in nsenter | slurmscriptd) continue ;; esac
    echo "$p:$(tr '\0' ' ' <"/proc/$p/cmdline" 2>/dev/null | cut -c1-80)"
  done
}

cluster_down() {
  [ -n "$SLURM_WORK" ] || return 0
  local p n
  if [ ${#SLURM_NODES[@]} -gt 0 ] && [ -n "${SLURM_HOLD[node1]:-}" ]; then
    on node1 scancel --quiet --user=root >/dev/null 2>&1
  fi
  for p in "${SLURM_DAEMONS[@]}"; do slurm_ours "$p" && kill -TERM "$p" 2>/dev/null; done
  for _ in $(seq 50); do
    local any=0
    for p in "${SLURM_DAEMONS[@]}"; do slurm_ours "$p" && any=1; done
    [ $any = 0 ] && break
    sleep 0.1
  done
  # Whatever is left in the nodes' namespaces (job steps, slurmstepd), then the holders.
  for p in $(slurm_ns_pids); do
    local hold=0
    for n in "${SLURM_NODES[@]}"; do [ "$p" = "${SLURM_HOLD[$n]}" ] && hold=1; done
    [ $hold = 0 ] && kill -KILL "$p" 2>/dev/null
  done
  for p in "${SLURM_DAEMONS[@]}"; do slurm_ours "$p" && kill -KILL "$p" 2>/dev/null; done
  for n in "${SLURM_NODES[@]}"; do
    p=${SLURM_HOLD[$n]}
    slurm_ours "$p" && kill -KILL "$p" 2>/dev/null
  done
  wait 2>/dev/null
  SLURM_NODES=()
}

cluster_up() {  # cluster_up N WORK
  local count=$1 k n
  SLURM_WORK=$2
  [ "$(id -u)" -eq 0 ] || skip "needs root (namespaces, slurmd)"
  for exe in munged slurmctld slurmd sbatch srun squeue scancel unshare nsenter ip; do
    command -v "$exe" >/dev/null || skip "no $exe (Debian packages slurm-wlm, munge, util-linux, iproute2: deploy/install_deps.sh)"
  done
  rm -rf "$SLURM_WORK"
  mkdir -p "$SLURM_WORK"/{etc,munge,state,log,run} || fail "cannot make $SLURM_WORK"
  chmod 700 "$SLURM_WORK/munge"
  dd if=/dev/urandom of="$SLURM_WORK/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$SLURM_WORK/munge/munge.key"
  {
    echo "127.0.0.1 localhost"
    for k in $(seq "$count"); do echo "10.79.0.$k node$k"; done
  } >"$SLURM_WORK/etc/hosts"
  for k in $(seq "$count"); do
    n=node$k
    # The holder: its namespaces live as long as it does.
    unshare --net --uts --mount -- sh -c "mount --bind '$SLURM_WORK/etc/hosts' /etc/hosts && hostname $n && exec sleep 1000000" &
    SLURM_HOLD[$n]=$!
    disown "$!"  # still our child (strays, slurm_ours), but no job-control chatter when it is killed
    SLURM_NODES+=("$n")
  done
  for n in "${SLURM_NODES[@]}"; do
    local ok=0
    for _ in $(seq 100); do
      [ "$(on "$n" hostname 2>/dev/null)" = "$n" ] && { ok=1; break; }
      sleep 0.05
    done
    [ $ok = 1 ] || skip "cannot make the namespaces of $n (network, UTS, mount)"
  done
  on node1 ip link set lo up && on node1 ip link add br0 type bridge && on node1 ip addr add 10.79.0.1/24 dev br0 &&
    on node1 ip link set br0 up || skip "cannot make a bridge in a network namespace"
  for k in $(seq 2 "$count"); do
    n=node$k
    on node1 ip link add "v$k" type veth peer name eth0 netns "${SLURM_HOLD[$n]}" && on node1 ip link set "v$k" master br0 &&
      on node1 ip link set "v$k" up && on "$n" ip link set lo up && on "$n" ip addr add "10.79.0.$k/24" dev eth0 &&
      on "$n" ip link set eth0 up || skip "cannot make the veth link of $n"
  done
  local cpus
  cpus=$(nproc)
  cat >"$SLURM_WORK/etc/slurm.conf" <<CONF
# The test cluster's own configuration (tests/slurm/cluster.sh).
ClusterName=swarmtest
SlurmctldHost=node1(10.79.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SLURM_WORK/munge/munge.socket
StateSaveLocation=$SLURM_WORK/state
SlurmdSpoolDir=$SLURM_WORK/spool/%n
SlurmctldPidFile=$SLURM_WORK/run/slurmctld.pid
SlurmdPidFile=$SLURM_WORK/run/slurmd-%n.pid
SlurmctldLogFile=$SLURM_WORK/log/slurmctld.log
SlurmdLogFile=$SLURM_WORK/log/slurmd-%n.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SlurmdTimeout=60
InactiveLimit=0
KillWait=5
MinJobAge=600
MaxArraySize=10000
SchedulerParameters=defer_batch
NodeName=DEFAULT CPUs=$cpus RealMemory=1 State=UNKNOWN
CONF
  for k in $(seq "$count"); do
    echo "NodeName=node$k NodeAddr=10.79.0.$k NodeHostname=node$k" >>"$SLURM_WORK/etc/slurm.conf"
  done
  echo "PartitionName=main Nodes=ALL Default=YES MaxTime=INFINITE State=UP" >>"$SLURM_WORK/etc/slurm.conf"
  mkdir -p "$SLURM_WORK"/spool/node{1..9}
  # One munged for all nodes (one machine, one socket in the work folder).
  SLURM_CONF="$SLURM_WORK/etc/slurm.conf" nsenter -t "${SLURM_HOLD[node1]}" -n -u -m -- munged -F --force --socket="$SLURM_WORK/munge/munge.socket" --key-file="$SLURM_WORK/munge/munge.key" \
    --pid-file="$SLURM_WORK/run/munged.pid" --log-file="$SLURM_WORK/log/munged.log" \
    --seed-file="$SLURM_WORK/munge/munged.seed" >"$SLURM_WORK/log/munged.out" 2>&1 &
  SLURM_DAEMONS+=($!)
  disown "$!"
  for _ in $(seq 100); do [ -S "$SLURM_WORK/munge/munge.socket" ] && break; sleep 0.05; done
  [ -S "$SLURM_WORK/munge/munge.socket" ] || fail "munged did not start: $(tail -n 3 "$SLURM_WORK/log/munged.log" "$SLURM_WORK/log/munged.out" 2>/dev/null)"
  SLURM_CONF="$SLURM_WORK/etc/slurm.conf" nsenter -t "${SLURM_HOLD[node1]}" -n -u -m -- slurmctld -D -i -f "$SLURM_WORK/etc/slurm.conf" >"$SLURM_WORK/log/slurmctld.out" 2>&1 &
  SLURM_DAEMONS+=($!)
  disown "$!"
  for n in "${SLURM_NODES[@]}"; do
    SLURM_CONF="$SLURM_WORK/etc/slurm.conf" nsenter -t "${SLURM_HOLD[$n]}" -n -u -m -- slurmd -D -f "$SLURM_WORK/etc/slurm.conf" >"$SLURM_WORK/log/slurmd-$n.out" 2>&1 &
    SLURM_DAEMONS+=($!)
    disown "$!"
  done
  # Every node idle.
  local idle=0
  for _ in $(seq 600); do
    idle=$(on node1 sinfo -h -N -o '%N %t' 2>/dev/null | grep -c ' idle$')
    [ "$idle" = "$count" ] && break
    sleep 0.1
  done
  [ "$idle" = "$count" ] || fail "the test cluster did not come up ($idle of $count nodes idle): $(on node1 sinfo -N 2>&1 | tr '\n' ';') $(tail -n 5 "$SLURM_WORK/log/slurmctld.log" | tr '\n' ';')"
}
