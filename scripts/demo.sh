#!/usr/bin/env bash
# The main job on the bundled fixtures (fixtures/twin: a campaign of the seed's lab made by
# the digital twin), end to end: set-up, build, then `blastlab demo` (= `blastlab campaign
# fixtures/twin --out OUT_DIR`): calibrate the rod on the direct shots, reduce every foam
# shot, the RPPL and finite-volume models, the critical-length brackets beside the models',
# each shot's filtered record, traces, plot and reduction, and a summary. Results go to
# OUT_DIR (default demo-out/). scripts/tour.sh shows the other commands.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-demo-out}"
bash scripts/setup.sh
cargo build --release --locked --quiet
target/release/blastlab demo "$out"
