#!/usr/bin/env bash
# A tour of the commands beyond the main job (scripts/demo.sh): describe the foundation
# records, convert each into the other layouts, import the foreign DAQ exports and filter
# them (ring period of the bar found from the spectrum), the RPPL and finite-volume models of
# cement-foam specimens, the shock tube with the seed's nozzle, the foam coupled to the gas,
# the cladding design of the seed's example, and the digital twin. Results go to OUT_DIR
# (default tour-out/).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-tour-out}"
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
echo "== blastlab model rppl: cement-384 specimens under a 1.2 MPa, 10 ms blast"
for L in 110mm 200mm 400mm; do
  "$bl" model rppl --material cement-384 --length "$L" --load friedlander:1.2MPa:10ms:1.0
done
echo "== blastlab model fv: the same specimens, finite volumes on the aluminium rod (JSON in $out)"
for L in 110mm 200mm 400mm; do
  "$bl" model fv --material cement-384 --length "$L" --cells 200 --load friedlander:1.2MPa:10ms:1.0 \
    --boundary elastic:2700kg/m3:5100m/s --t-end 12ms
  "$bl" model fv --material cement-384 --length "$L" --cells 200 --load friedlander:1.2MPa:10ms:1.0 \
    --boundary elastic:2700kg/m3:5100m/s --t-end 12ms --json > "$out/fv-cement-384-$L.json"
done
echo "== blastlab tube: the seed's tube (helium driver, 8.9 cm to 4.5 cm nozzle) at P1 and P2 (JSON in $out)"
"$bl" tube --driver helium:10bar:1.3m --driven air:1bar:3.3m --nozzle 8.9cm:4.5cm:20cm --t-end 10ms
"$bl" tube --driver helium:10bar:1.3m --driven air:1bar:3.3m --nozzle 8.9cm:4.5cm:20cm --t-end 10ms \
  --json > "$out/tube-helium-10bar.json"
echo "== blastlab fsi: Ch. 3's aluminium foams at the end of the tube, coupled and uncoupled (plots in $out/fsi-*)"
for m in al-foam-150 al-foam-350; do
  "$bl" fsi --material "$m" --length 1m --tube "--driver air:150atm:7.5cm:2270K --driven air:1atm:1.425m --cells 1000" \
    --out "$out/fsi-$m"
done
echo "== blastlab design: the seed's worked example (Sec 6.3)"
"$bl" design --foam sigma0=3.27MPa,eps_d=0.5,rho=60 --structure k=5.38e8,m=193.53,yc=10mm,sigma_as=3.27MPa \
  --blast 6MPa:3.3kPa.s --blast 7.7MPa:3kPa.s --blast 5MPa:2.8kPa.s --blast 10MPa:2.5kPa.s --blast 9MPa:2kPa.s \
  --out "$out/design"
echo "== blastlab twin: a campaign of the lab computed from the physics (records and truth in $out/twin)"
"$bl" twin fixtures/twin/campaign.toml "$out/twin"
echo
echo "tour results in $out/:"
ls -1 "$out"
