#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz (clang, ASan + UBSan, coverage) and runs each for a bounded time.
#   tests/fuzz/run.sh [build dir (build/fuzz)] [seconds per harness (20)] [harnesses at once (2)] [harness...]
# (FUZZ_BUILD=0 skips configuring and building.)
# Each harness starts from its seeds, corpus/<name>/, and grows a working corpus in <build>/corpus/<name>/ (the
# seeds stay as they are); a crash, leak, timeout or UBSan report leaves its input in <build>/artifacts/ and makes
# the run fail. The last line of each harness's summary is libFuzzer's: executions, coverage (cov: edges, ft:
# features), corpus size.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/fuzz}
seconds=${2:-20}
jobs=${3:-2}
shift $(( $# < 3 ? $# : 3 ))
harnesses=("$@")
if [ ${#harnesses[@]} -eq 0 ]; then
  harnesses=(graph_file set_override image_codec ply_mesh pnn_model code_book bop_json bop_csv mcap_file foxglove_client_op)
fi

# Only what the harnesses link: the framework, the reader libraries and the plugins the validator harnesses load;
# -O1 with line tables, as libFuzzer suggests, and assertions on.
if [ "${FUZZ_BUILD:-1}" = 1 ]; then  # FUZZ_BUILD=0: run what is built
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DCMAKE_CXX_COMPILER=clang++ -DPUSHFLOW_FUZZ=ON -DPUSHFLOW_BUILD_TESTS=OFF -DPUSHFLOW_WERROR=OFF \
  -DPUSHFLOW_ONLY="scalar_source;scalar_relay;pose_error;pose_switch;surface_codes;object_model;camera;roi;pnn;pose_metrics;mcap;message_schema;foxglove_bridge" > /dev/null
nice -n 10 cmake --build "$build" -j"$jobs" --target pushflow_fuzz
fi

supp="$PWD/tools/sanitizers"
export ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp
export LSAN_OPTIONS=suppressions=$supp/lsan.supp
mkdir -p "$build/artifacts" "$build/logs" "$build/tmp"
export TMPDIR=$PWD/$build/tmp  # the harnesses' scratch files
# Special files the graph_file seeds extend (corpus/graph_file/invalid_extends_*): a FIFO and a symlink loop.
[ -p "$TMPDIR/fuzz_fifo.pbtxt" ] || mkfifo "$TMPDIR/fuzz_fifo.pbtxt"
ln -sfn fuzz_loop_b.pbtxt "$TMPDIR/fuzz_loop_a.pbtxt"
ln -sfn fuzz_loop_a.pbtxt "$TMPDIR/fuzz_loop_b.pbtxt"

run_one() {
  local name=$1
  mkdir -p "$build/corpus/$name"
  nice -n 10 "$build/bin/${name}_fuzz" "$build/corpus/$name" "tests/fuzz/corpus/$name" \
    -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$name-" > "$build/logs/$name.log" 2>&1
}

failed=()
pids=()
names=()
finish() {  # waits for the oldest running harness and reports it
  local name=${names[0]} pid=${pids[0]}
  names=("${names[@]:1}")
  pids=("${pids[@]:1}")
  if wait "$pid"; then
    printf '%-14s ok   %s\n' "$name" "$(grep -E '^#[0-9]+.*DONE' "$build/logs/$name.log" | tail -1)"
  else
    printf '%-14s FAILED (log %s)\n' "$name" "$build/logs/$name.log"
    grep -E 'ERROR|SUMMARY|runtime error|check failed|Test unit written' "$build/logs/$name.log" | head -8
    failed+=("$name")
  fi
}
for name in "${harnesses[@]}"; do
  run_one "$name" &
  pids+=($!)
  names+=("$name")
  if [ ${#pids[@]} -ge "$jobs" ]; then finish; fi
done
while [ ${#pids[@]} -gt 0 ]; do finish; done

if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: ${#failed[@]} harness(es) failed: ${failed[*]} (inputs in $build/artifacts/)"
  exit 1
fi
echo "fuzz: ${#harnesses[@]} harnesses, ${seconds} s each, no failure"
