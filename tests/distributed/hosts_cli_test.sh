#!/usr/bin/env bash
# `swarm run --hosts` on bad input: one line naming the file, the key and the
# value, exit code 2, nothing started (no run folder, no process, no SSH).
# Usage: hosts_cli_test.sh BIN_DIR WORK_DIR
set -u
BIN=${1:?usage: hosts_cli_test.sh BIN_DIR WORK_DIR}
WORK=${2:?usage: hosts_cli_test.sh BIN_DIR WORK_DIR}
rm -rf "$WORK" && mkdir -p "$WORK" || exit 1
fail() { echo "hosts_cli_test: FAIL: $*" >&2; exit 1; }
n=0
expect_bad() {  # expect_bad 'YAML' 'EXPECTED PREFIX' [swarm run options...]
  local yaml=$1 want=$2
  shift 2
  n=$((n + 1))
  local f=$WORK/h$n.yaml out=$WORK/out$n
  printf '%s\n' "$yaml" >"$f"
  "$BIN/swarm" run --robots 10 --steps 100 --hosts "$f" --out "$out" "$@" >"$WORK/o$n" 2>"$WORK/e$n"
  local rc=$?
  [ $rc -eq 2 ] || fail "case $n: exit $rc, not 2: $(cat "$WORK/e$n")"
  [ "$(wc -l <"$WORK/e$n")" -eq 1 ] || fail "case $n: not one line on stderr: $(cat "$WORK/e$n")"
  grep -qF -- "$want" "$WORK/e$n" || fail "case $n: '$(cat "$WORK/e$n")' lacks '$want'"
  [ ! -e "$out" ] || fail "case $n: the run folder $out was created"
  [ ! -s "$WORK/o$n" ] || fail "case $n: printed on stdout: $(cat "$WORK/o$n")"
}
expect_bad 'hosts: [{address: 10.0.0.2, agnets: 3}]' "h1.yaml: key 'hosts[0].agnets': value '3': unknown key"
expect_bad 'hosts: [{address: 10.0.0.300}]' "key 'hosts[0].address': value '10.0.0.300': not an IPv4 address"
expect_bad 'hosts: [{address: 10.0.0.2, agents: 6}, {address: 10.0.0.3, agents: 6}]' "key 'hosts[1].agents': value '6': the agents counts sum to 12, more than the run's 10 robots"
expect_bad 'hosts: [{address: 10.0.0.2, agents: 4}]' "key 'hosts': value '1 hosts'"
expect_bad 'hosts: [{address: 10.0.0.2, port: 0}]' "key 'hosts[0].port': value '0'"
expect_bad 'world: {address: 10.0.0.1}' "key 'hosts': value '': missing"
expect_bad 'ssh_config: nonexistent.cfg
world: {address: 127.0.0.1}
hosts: [{address: 10.0.0.2}]' "key 'ssh_config': value '$WORK/nonexistent.cfg': no such file"
expect_bad 'world: {address: 192.0.2.77}
hosts: [{address: 10.0.0.2}]' "key 'world.address': value '192.0.2.77': not an address of this host"
expect_bad 'hosts: [{address: 10.0.0.2}]' "--hosts: value '$WORK/h9.yaml': not with --distributed" --distributed
"$BIN/swarm" run --hosts "$WORK/none.yaml" --out "$WORK/none" 2>"$WORK/e-none"
rc=$?
[ $rc -eq 2 ] && grep -qF "$WORK/none.yaml: key '(file)'" "$WORK/e-none" || fail "a missing hosts file: exit $rc: $(cat "$WORK/e-none")"
echo "hosts_cli_test: passed ($((n + 1)) bad hosts files: exit 2, one line, nothing started)"
