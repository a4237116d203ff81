#!/usr/bin/env bash
# The README's two set-up commands:
#   deploy/setup.sh run  [swarm run options...]  install what is missing, build, run the default scenario
#   deploy/setup.sh test [ctest options...]      install what is missing, build, run the default test suite
# Also: deploy/setup.sh build (install and build only).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

what=${1:-run}
shift || true

"$root/deploy/install_deps.sh"
# SWARM_WERROR=ON (as .ci/run sets it): every warning fails the build.
cmake --preset release -DSWARM_WERROR="${SWARM_WERROR:-OFF}" >/dev/null
cmake --build --preset release -j "$(nproc)"

case "$what" in
  build) ;;
  run)
    exec "$root/build/bin/swarm" run "$root/deploy/scenarios/default.yaml" "$@"
    ;;
  test)
    # The default suite: unit and integration tests. Long experiments carry the
    # label "long" and run with: ctest --test-dir build -L long
    exec ctest --test-dir "$root/build" --output-on-failure -LE long -j 2 "$@"
    ;;
  *)
    echo "usage: deploy/setup.sh run|test|build [options]" >&2
    exit 2
    ;;
esac
