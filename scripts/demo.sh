#!/usr/bin/env bash
# The main job on the bundled fixtures (fixtures/twin: a campaign of the seed's lab made by
# the digital twin), end to end: set-up, build, then `blastlab demo`: calibrate the rod on
# the direct shots, filter and calibrate every foam shot, the figures of each shot and the
# critical-length brackets, the RPPL and finite-volume models, traces, SVG plots and a
# summary. Results go to OUT_DIR (default demo-out/). scripts/tour.sh shows the other
# commands.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-demo-out}"
bash scripts/setup.sh
cargo build --release --locked --quiet
target/release/blastlab demo "$out"
