#!/bin/sh
# sdk_package_test.sh BUILD_DIR SOURCE_DIR TMP_DIR: the SDK as a user outside the
# tree gets it. Installs BUILD_DIR's sdk component into TMP_DIR/prefix, copies
# robot_agent/examples out of the tree, builds it there with its own
# CMakeLists.txt (find_package(swarm) -> swarm::sdk) and, by hand, with
# pkg-config's flags; each program must answer --version and --help as
# neighbour_keeper does. Nothing of the source tree is on the include path.
set -eu
build=$1
src=$2
tmp=$3
rm -rf "$tmp"
mkdir -p "$tmp"
prefix=$tmp/prefix
cmake --install "$build" --prefix "$prefix" --component sdk > "$tmp/install.log"
test -f "$prefix/include/swarm/robot_agent/sdk/swarm_sdk.hpp" || { echo "FAIL: swarm_sdk.hpp not installed"; exit 1; }
cp -r "$src/robot_agent/examples" "$tmp/examples"

check() {  # check PROGRAM: --version and --help as the in-tree build's
  out=$("$1" --version)
  case "$out" in
    "neighbour_keeper "*" (commit "*")") ;;
    *) echo "FAIL: $1 --version said: $out"; exit 1 ;;
  esac
  "$1" --help | grep -q -- "--scenario" || { echo "FAIL: $1 --help lacks --scenario"; exit 1; }
}

# 1. CMake: the example folder's own CMakeLists.txt against the installed package.
generator=""
command -v ninja > /dev/null 2>&1 && generator="-G Ninja"
# shellcheck disable=SC2086
cmake -S "$tmp/examples" -B "$tmp/build" $generator -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DCMAKE_PREFIX_PATH="$prefix" \
  > "$tmp/configure.log" 2>&1 || { cat "$tmp/configure.log"; echo "FAIL: the example does not configure"; exit 1; }
cmake --build "$tmp/build" > "$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; echo "FAIL: the example does not build"; exit 1; }
check "$tmp/build/neighbour_keeper"
test -f "$tmp/build/compile_commands.json" || { echo "FAIL: no compile_commands.json"; exit 1; }
for d in robot_agent deploy idl; do  # (TMP_DIR may lie in the build folder, itself in the tree)
  if grep -q -- "$src/$d" "$tmp/build/compile_commands.json"; then
    echo "FAIL: the out-of-tree build reads the source tree's $d/"; exit 1
  fi
done

# 2. pkg-config: one compiler line.
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
flags=$(pkg-config --cflags --libs swarm) || { echo "FAIL: pkg-config swarm"; exit 1; }
# shellcheck disable=SC2086
mkdir -p "$tmp/pc"
c++ -O1 -o "$tmp/pc/neighbour_keeper" "$tmp/examples/neighbour_keeper.cpp" $flags \
  > "$tmp/pc.log" 2>&1 || { cat "$tmp/pc.log"; echo "FAIL: the pkg-config build"; exit 1; }
check "$tmp/pc/neighbour_keeper"
echo "sdk_package_test: the example builds out of the tree with CMake and with pkg-config"
