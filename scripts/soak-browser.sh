#!/usr/bin/env bash
# The browser soaks, on demand (after `cargo xtask build`): 5 minutes of the sample recording
# with the JS heap and the WASM memory checked (tests/e2e/soak.test.mjs; CI runs 30 s), and
# 60 s under CPU throttling ×6 (tests/e2e/throttle.test.mjs; CI runs 20 s). Prints the figures.
set -euo pipefail
cd "$(dirname "$0")/.."
SOAK_SECONDS="${SOAK_SECONDS:-300}" nice -n 10 node --test tests/e2e/soak.test.mjs
THROTTLE_SECONDS="${THROTTLE_SECONDS:-60}" nice -n 10 node --test tests/e2e/throttle.test.mjs
