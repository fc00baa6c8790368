#!/usr/bin/env bash
# The install test (ctest label `install`): installs the build into a fresh prefix, builds this folder's plugin
# against it with find_package(pushflow), and drives it with the installed CLI; the installed Python tools run a
# short soak with it.
# usage: install_test.sh BUILD_DIR [CMAKE [GENERATOR [CXX_COMPILER]]]
set -euo pipefail
build_dir=$1
cmake=${2:-cmake}
generator=${3:-}
cxx=${4:-}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/pushflow-install-test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
unset PUSHFLOW_PLUGIN_PATH  # only the installed folders and --plugin-path count

step() { echo "== $*"; }
step "install into $prefix"
"$cmake" --install "$build_dir" --prefix "$prefix" > "$tmp/install.log"
test -x "$prefix/bin/pushflow"
test -f "$prefix/include/pushflow/pushflow.h"
test -f "$prefix/include/pushflow/messages.pb.h"
test ! -e "$prefix/include/pushflow/runtime"

step "configure and build the plugin against the installed SDK"
"$cmake" -S "$here" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  ${generator:+-G "$generator"} ${cxx:+-DCMAKE_CXX_COMPILER="$cxx"} > "$tmp/configure.log" \
  || { cat "$tmp/configure.log"; exit 1; }
"$cmake" --build "$tmp/build" -j2
plugin_dir=$tmp/build/plugins
test -f "$plugin_dir/libpushflow_moving_average.so"

step "the installed CLI finds the shipped plugins by itself, in the prefix"
out=$("$prefix/bin/pushflow" inspect scalar_source)
echo "$out" | head -3
grep -q "file: $prefix/lib.*/pushflow/plugins/libpushflow_scalar_source.so" <<< "$out"

step "inspect the new plugin"
out=$("$prefix/bin/pushflow" inspect moving_average --plugin-path "$plugin_dir")
echo "$out"
grep -q "file: $plugin_dir/libpushflow_moving_average.so" <<< "$out"
grep -q "window" <<< "$out"

step "run a graph with it"
out=$("$prefix/bin/pushflow" run "$here/moving_average.pbtxt" --plugin-path "$plugin_dir" 2>&1)
echo "$out"
grep -q "moving_average: 10 values, last mean 7.50" <<< "$out"

step "installed into the prefix, the plugin is found without --plugin-path"
"$cmake" --install "$tmp/build" --prefix "$prefix" > /dev/null
"$prefix/bin/pushflow" inspect moving_average | grep -q "file: $prefix/lib.*/pushflow/plugins/libpushflow_moving_average.so"

step "the Python tools, installed beside their package, run the installed CLI on the installed graphs"
for tool in experiment soak summarize-trials; do "$prefix/bin/pushflow-$tool" --help > /dev/null; done
(cd "$tmp" && "$prefix/bin/pushflow-soak" --trials 2 --duration 2 --timeout-s 60 --out "$tmp/soak") \
  > "$tmp/soak.log" 2>&1 || { cat "$tmp/soak.log"; exit 1; }
grep -q "2 of 2 trials passed every check" "$tmp/soak/table.md"
grep -q "^| 0 | soak_vision.pbtxt" "$tmp/soak/runs.md"

step "pkg-config"
pc=$(find "$prefix" -name pushflow.pc)
PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --cflags --libs pushflow | tee "$tmp/pc.txt"
grep -q -- "-lpushflow_sdk" "$tmp/pc.txt"
test -f "$(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --variable=includedir pushflow)/pushflow/pushflow.h"
echo "install test passed"
