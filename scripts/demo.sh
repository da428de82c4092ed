#!/usr/bin/env bash
# The main job on the bundled fixtures, end to end as far as blastlab reaches today:
# describe every fixture record, convert each into the other layouts, import the foreign
# DAQ exports and filter them (ring period of the bar found from the spectrum). Results go to OUT_DIR (default demo-out/).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-demo-out}"
bash scripts/setup.sh
cargo build --release --locked --quiet
bl=target/release/blastlab
mkdir -p "$out"
for f in fixtures/foundation/S001.h5 fixtures/foundation/S001.mcap fixtures/foundation/S001.csv; do
  echo "== blastlab info $f"
  "$bl" info "$f"
done
"$bl" convert fixtures/foundation/S001.h5 "$out/S001.mcap"
"$bl" convert fixtures/foundation/S001.mcap "$out/S001.csv"
"$bl" convert fixtures/foundation/S001.csv "$out/S001.h5"
for f in fixtures/external-daq/*.txt; do
  name=$(basename "$f" .txt)
  echo "== blastlab import $f"
  "$bl" import "$f" "$out/$name.h5" --rename A1=SG1,A2=SG2,A3=SG3,A4=SG4 --set kind=other
  "$bl" info "$out/$name.h5" --json > "$out/$name.info.json"
  echo "== blastlab filter $out/$name.h5 (incident-bar gauges)"
  "$bl" filter "$out/$name.h5" "$out/$name-filtered.h5" --gauges SG1,SG2
done
echo
echo "demo results in $out/:"
ls -1 "$out"
