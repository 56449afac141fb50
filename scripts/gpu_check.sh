#!/usr/bin/env bash
# The sweep on a real GPU, for when a GPU machine is at hand (a short, prepared run):
# builds, runs the GPU equality tests (which must not skip), the GPU and CPU sweep benches, and
# prints the adapter and the figures. About 15 min on a fresh machine (the build), seconds after.
#
#   scripts/gpu_check.sh            # everything
#   QUICK=1 scripts/gpu_check.sh    # skip the criterion benches: equality and one timed sweep
set -euo pipefail
cd "$(dirname "$0")/.."
export TIKITAKA_REQUIRE_GPU=1
command -v nvidia-smi >/dev/null && nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv || true
cargo build --release --locked
echo "== GPU equality tests (bit-equal to the reference except near-ties)"
cargo test --release --locked --test sweep_gpu -- --nocapture
echo "== one scene, each backend"
for b in gpu cpu; do
  target/release/tikitaka sweep --random 42 --backend "$b" --repeat 20 --compare-reference 2>/dev/null | head -4
done
if [ -z "${QUICK:-}" ]; then
  echo "== criterion: gpu and cpu"
  cargo bench --locked --bench sweep -- gpu 2>&1 | grep -E "time:|gpu" || true
  cargo bench --locked --bench sweep -- cpu 2>&1 | grep -E "time:|cpu" || true
fi
