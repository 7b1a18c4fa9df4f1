#!/bin/sh
# Builds the benchmark module and runs ../shared/bench's harness: OpenCV.js and this project's
# kernels in one Node process, interleaved, with validation against OpenCV's outputs.
#   bench-wasm/run.sh [extra pipeline.mjs arguments, e.g. --iters 100 --steps gray,blur]
# Writes target/bench-pkg/ (the wasm-bindgen module), target/bench-harness/ (a copy of the
# shared harness with its node_modules; /work/shared is never written) and
# target/bench-results/vision-<date>.{json,txt}.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
shared=${BENCH_HARNESS:-$root/../shared/bench}
pkg=$root/target/bench-pkg
harness=$root/target/bench-harness
results=$root/target/bench-results
mkdir -p "$results"

# 1. The module: release wasm32 with SIMD128 (.cargo/config.toml), then wasm-bindgen --target web.
cargo build --release --target wasm32-unknown-unknown -p sightline-bench
wasm-bindgen --target web --remove-name-section --remove-producers-section \
  --out-dir "$pkg" "$root/target/wasm32-unknown-unknown/release/sightline_bench.wasm"
gzip -9 -c "$pkg/sightline_bench_bg.wasm" > "$pkg/sightline_bench_bg.wasm.gz"
echo "module: $(wc -c < "$pkg/sightline_bench_bg.wasm") bytes, $(wc -c < "$pkg/sightline_bench_bg.wasm.gz") gzipped" >&2

# 2. A private copy of the harness (its package-lock pins OpenCV.js), refreshed from shared/.
mkdir -p "$harness"
cp -R "$shared"/. "$harness"/
chmod -R u+w "$harness"
(cd "$harness" && npm ci --no-audit --no-fund --silent)

# 3. Both implementations in one process; the table and validation on stdout, JSON kept.
stamp=$(date +%Y%m%d-%H%M%S)
cd "$harness"
node pipeline.mjs --impl opencv --impl project --module "$pkg/sightline_bench.js" \
  --res 640x480,1280x720 --json "$results/vision-$stamp.json" "$@" | tee "$results/vision-$stamp.txt"
