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
  libssl-dev openssl
  libcpp-httplib-dev chromium ffmpeg nodejs
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# npm comes with some builds of nodejs (NodeSource's); Debian's is a package of its own.
if ! command -v npm >/dev/null; then missing+=(npm); fi
# swarm view's browser tests: puppeteer-core (npm, pinned by package-lock.json)
# into deploy/view/test/node_modules, driving Debian's /usr/bin/chromium.
view_tests="$(cd "$(dirname "$0")" && pwd)/view/test"
install_view_tests() {
  if [ ! -d "$view_tests/node_modules/puppeteer-core" ] && command -v npm >/dev/null; then
    echo "[setup] npm ci in $view_tests" >&2
    (cd "$view_tests" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  fi
}
if [ ${#missing[@]} -eq 0 ]; then
  install_view_tests
  exit 0
fi

echo "[setup] installing: ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
install_view_tests
