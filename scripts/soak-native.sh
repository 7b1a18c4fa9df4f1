#!/usr/bin/env bash
# The native soak, on demand: one engine runs 10⁵ frames (SOAK_FRAMES) of a looping walk and
# its heap must stay flat (tests/soak.rs; CI runs 10³ frames). Prints the figures.
set -euo pipefail
cd "$(dirname "$0")/.."
SOAK_FRAMES="${SOAK_FRAMES:-100000}" nice -n 10 cargo test --release -p sightline --test soak -- --nocapture
