#!/usr/bin/env bash
# Runs every fuzz target for a fixed number of executions (default 1 000 000 each).
#
#   fuzz/run.sh [RUNS] [TARGET ..]
#
# Needs cargo-fuzz (`cargo install cargo-fuzz`). libFuzzer needs nightly features: on a
# stable toolchain RUSTC_BOOTSTRAP=1 unlocks them. No sanitizer (safe Rust; panics and
# aborts are what is hunted), debug assertions on (overflow checks). New inputs go to
# fuzz/work/<target> (ignored); the committed seeds in fuzz/corpus/<target> are read only.
# A crash leaves its input in fuzz/artifacts/<target>/ and makes this script exit non-zero.
set -euo pipefail
cd "$(dirname "$0")"
runs="${1:-1000000}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(scene_toml robot_toml jsonl traj_request)
fi
export RUSTC_BOOTSTRAP=1
status=0
for target in "${targets[@]}"; do
    mkdir -p "work/$target"
    echo "== $target: $runs runs"
    if ! cargo fuzz run --sanitizer none "$target" "work/$target" "corpus/$target" -- \
        -runs="$runs" -max_len=4096 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1; then
        echo "== $target: FAILED (see fuzz/artifacts/$target/)"
        status=1
    fi
done
exit $status
