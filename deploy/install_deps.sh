#!/usr/bin/env bash
# Installs the Debian packages the emulator builds and tests with, when any is
# missing, and the npm packages of `swarm export` (deploy/export, from its
# package-lock.json) into deploy/export/node_modules. Needs root (or sudo) for
# the Debian part. Safe to run again: it does nothing when all are there.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  cyclonedds-dev cyclonedds-tools  # idlc; ddsperf, the round-trip anchor of tests/bench/bench.sh
  libbox2d-dev libeigen3-dev libyaml-cpp-dev libcli11-dev libspdlog-dev
  libgtest-dev libboost-graph-dev libsqlite3-dev nlohmann-json3-dev
  python3 python3-matplotlib python3-yaml python3-pandas
  iproute2 procps nftables
  openssh-client openssh-server
  slurm-wlm munge  # swarm sweep/run --slurm (sbatch, srun, squeue); tests/slurm starts its own slurmctld, slurmd, munged
  libssl-dev openssl
  libcpp-httplib-dev chromium ffmpeg
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# Node.js and npm for swarm export: Debian's nodejs and npm, unless a node
# with npm is already there (a Node.js package that bundles npm, for one).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  for p in nodejs npm; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "[setup] installing: ${missing[*]}" >&2
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# swarm export's npm packages (@mcap/core, @foxglove/schemas, @foxglove/wasm-zstd, yaml), exactly as
# locked; again only when the lock file changed since the last install.
export_dir=$(cd "$(dirname "$0")/export" && pwd)
stamp="$export_dir/node_modules/.swarm-installed-lock"
if ! cmp -s "$export_dir/package-lock.json" "$stamp" 2>/dev/null; then
  echo "[setup] npm ci in deploy/export" >&2
  (cd "$export_dir" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  cp "$export_dir/package-lock.json" "$stamp"
fi

# swarm view's browser tests: puppeteer-core (npm, pinned by package-lock.json)
# into deploy/view/test/node_modules, driving Debian's /usr/bin/chromium.
view_tests="$(cd "$(dirname "$0")" && pwd)/view/test"
if ! cmp -s "$view_tests/package-lock.json" "$view_tests/node_modules/.swarm-installed-lock" 2>/dev/null; then
  echo "[setup] npm ci in deploy/view/test" >&2
  (cd "$view_tests" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  cp "$view_tests/package-lock.json" "$view_tests/node_modules/.swarm-installed-lock"
fi
