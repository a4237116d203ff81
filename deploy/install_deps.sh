#!/usr/bin/env bash
# Installs the Debian packages the emulator builds and tests with, when any is
# missing. Needs root (or sudo). Safe to run again: it does nothing when all are there.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  cyclonedds-dev cyclonedds-tools
  libbox2d-dev libeigen3-dev libyaml-cpp-dev libcli11-dev libspdlog-dev
  libgtest-dev libboost-graph-dev libsqlite3-dev nlohmann-json3-dev
  python3 python3-matplotlib python3-yaml
  iproute2 procps nftables
  openssh-client openssh-server
  libssl-dev openssl
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "[setup] installing: ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
