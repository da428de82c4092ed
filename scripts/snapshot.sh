#!/bin/bash
# Every output a user sees, for comparing two builds byte for byte: stdout, stderr, the exit
# code and every file written, of ~60 commands over the bundled fixtures (good input and
# bad). A change that should not move any output (a refactor) is checked by
#
#   bash scripts/snapshot.sh OLD_BINARY /tmp/snap-old
#   bash scripts/snapshot.sh target/release/blastlab /tmp/snap-new
#   diff -r /tmp/snap-old /tmp/snap-new && echo identical
#
# Each command runs from a copy of the fixtures in a fresh folder, with its own empty
# calibration store and caches (HOME and XDG_* point inside OUT), so two runs see the same
# inputs. What differs between builds by design is written over in every output: the
# build's source hash (the "+..." of `blastlab_version`), the cache keys made with it (each
# `"key"` and the `.blastlab-outputs.json` ledger of a pipeline's folder) and the timings of
# the progress lines (`done in 0.42 s`); the caches themselves are kept out of the snapshot.
set -uo pipefail
bin=$(realpath "$1")
out=$(realpath -m "$2")
root=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$out"
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$root/fixtures" "$root/pipelines" "$root/studies" "$work/"
mkdir -p "$work/home"
export HOME="$work/home" XDG_CACHE_HOME="$work/home/cache" XDG_DATA_HOME="$work/home/data"
export XDG_CONFIG_HOME="$work/home/config" NO_COLOR=1
n=0

# run NAME ARGS...: the command's stdout, stderr and exit code, and the files it wrote under
# o/ (each one's bytes).
run() {
  local name=$1
  shift
  n=$((n + 1))
  local dir="$out/$(printf '%02d' $n)-$name"
  mkdir -p "$dir"
  rm -rf "$work/o"
  mkdir -p "$work/o"
  (cd "$work" && timeout 300 "$bin" "$@" >"$dir/stdout" 2>"$dir/stderr")
  echo $? >"$dir/exit"
  echo "$*" >"$dir/command"
  if [ -n "$(ls -A "$work/o")" ]; then
    cp -r "$work/o" "$dir/files"
  fi
  find "$dir" -name .blastlab-outputs.json -delete
  grep -rlI '' "$dir" 2>/dev/null |
    xargs -r sed -i -E 's/([0-9])\+[0-9a-f]{16}/\1+BUILD/g; s/"key": "[0-9a-f]{64}"/"key": "KEY"/g;
      s/ [0-9]+\.[0-9]+ s$/ T s/; s/ updates \([0-9.]+ s\)/ updates (T s)/'
}

F=fixtures/twin
# reading and converting
run info-csv info fixtures/foundation/S001.csv
run info-h5-json info fixtures/foundation/S001.h5 --json
run info-mcap info fixtures/foundation/S001.mcap --json
run info-external info fixtures/external-daq/SeeSst_SHPB_001_Ti25_30b_Al12b_0_001.txt --json
run info-kpa info fixtures/foreign/pandas-kpa.csv --json
run info-tdms info fixtures/foreign/nptdms-two-segments.tdms --json
run info-xlsx info fixtures/foreign/openpyxl-head.xlsx
run convert-csv-h5 convert fixtures/foundation/S001.csv o/S001.h5 --json
run convert-h5-mcap convert fixtures/foundation/S001.h5 o/S001.mcap
run convert-mcap-csv convert $F/F384-L200.mcap o/F384-L200.csv
run import-cama import fixtures/external-daq/CaMa_SHPB_003_Ti25_40b_Al12b_0_001.txt o/cama.h5 \
  --rename A1=SG1,A2=SG2 --set kind=other --set rod_id=SHPB-incident --json
run filter filter $F/F384-L200.mcap o/filtered.h5 --window auto --factor 6.13e5 --json
# calibration, reduction, campaign
run calibrate calibrate $F/D01.csv $F/D02.h5 $F/D03.mcap --rod R1 --json
run calibrate-save calibrate $F/D01.csv $F/D02.h5 $F/D03.mcap --rod R1 --save
run calibration-list calibration list --json
run calibration-list-text calibration list
run calibration-show calibration show R1
run calibration-show-json calibration show R1 --json
run bad-calibration-show calibration show R1 1999-01-01
run calibrate-window calibrate $F/D01.csv --rod R1 --window 80us
run bad-calibrate-window calibrate $F/D01.csv --rod R1 --window 3furlong
run bad-calibrate-rod calibrate $F/D01.csv --rod R9
run reduce-text reduce $F/F384-L200.mcap --factor 6.13e5 --models none
run reduce-json reduce $F/F480-L152-mid.h5 --factor 6.13e5 --models none --json
run reduce-models reduce $F/F384-L102.csv --factor 6.13e5 --json
run reduce-models-text reduce $F/F480-L76.h5 --factor 6.13e5
run reduce-direct reduce $F/D02.h5 --factor 6.13e5 --json
run reduce-direct-text reduce $F/D01.csv $F/F480-L115-low.mcap --factor 6.13e5 --models rppl --uncertainty mc:200
run reduce-out reduce $F/F384-L300.h5 --factor 6.13e5 --models rppl --out o/reduced
run campaign-none campaign $F --models none --json
run campaign-rppl campaign $F --models rppl --out o/c
run campaign-full campaign $F --out o/full
run demo demo o/demo --cache cache-demo
run run-shot run pipelines/shot.toml --explain
run run-design run pipelines/design.toml --cache cache-design --json
# a campaign of faulted instruments (the twin's faults: every verdict and action)
faults=("dead:SG3" "disconnected:SG4" "inverted:SG2" "gain:SG1:3" "gain:SG3:0.2" "spike:SG2:1V"
  "spike:P1:2V" "step:SG3:50mV" "drift:SG1:0.3V" "drift:P1:0.2V" "trigger:P1" "pretrigger:0.3ms"
  "dead:SG1\", \"dead:SG2" "swap:SG1:P2" "swap:P1:P2" "swap:P1:SG2" "dead:P1")
{
  printf '[blasts.p]\npulse = "friedlander:1.2MPa:6ms:1.0"\n'
  for k in "${!faults[@]}"; do
    printf '[[shot]]\nid = "F%02d"\nseed = %d\nlayout = "h5"\nkind = "foam"\nblast = "p"\n' $k $((300 + k))
    printf 'material = "cement-384"\nlength = "200mm"\nduration = "12ms"\nfaults = ["%s"]\n' "${faults[$k]}"
    printf '[[shot]]\nid = "D%02d"\nseed = %d\nlayout = "h5"\nkind = "direct"\nblast = "p"\n' $k $((400 + k))
    printf 'duration = "10ms"\nfaults = ["%s"]\n' "${faults[$k]}"
  done
} >"$work/faults.toml"
run twin-faulted twin faults.toml faulted --json
run campaign-faulted campaign faulted --factor 6.13e5 --models none --json
for k in "${!faults[@]}"; do
  id=$(printf '%02d' $k)
  run "reduce-faulted-F$id" reduce faulted/F$id.h5 --factor 6.13e5 --models none
  run "reduce-faulted-D$id" reduce faulted/D$id.h5 --factor 6.13e5 --models none --json
done
# materials and models
run material-list material list --json
run material-fit material fit $F/QS384.csv --json
run rppl model rppl --material cement-384 --length 150mm --load friedlander:1.1MPa:5ms:1.2 --json
run fv model fv --material cement-384 --length 100mm --cells 100 --load friedlander:2MPa:6ms:1.5 --t-end 8ms --json
run fv-text model fv --material cement-480 --length 80mm --cells 60 --load friedlander:1MPa:4ms:1 --t-end 6ms
run euler model euler --left 1,0,1 --right 0.125,0,0.1 --t-end 0.2 --cells 200 --json
run tube tube --driver helium:10bar:1.3m --driven air:1bar:3.3m --nozzle 8.9cm:4.5cm:20cm --t-end 10ms --json
run fsi fsi --material al-foam-350 --length 0.1m --tube sec3.6 --json
# the coupled foam's words, read by the resolver (issue 53), its text and charts from the library
run fsi-text fsi --material al-foam-350 --length 0.1m --tube sec3.6 --out plots
run fsi-fv-text fsi --material cement-384 --length 0.1m --tube sec3.6:40 --foam-model fv --foam-cells 40
run bad-fsi-envelope fsi --material al-foam-150 --length 0.1m --tube sec3.6 --foam-model fv
run bad-fsi-seed fsi --material al-foam-350 --length 0.1m --tube sec3.6:7
run bad-fsi-tube fsi --material al-foam-350 --length 0.1m --tube "--driver helium"
run bad-fsi-model fsi --material al-foam-350 --length 0.1m --tube sec3.6 --foam-model x
run bad-fsi-length fsi --material al-foam-350 --length 100 --tube sec3.6
run threat threat 100kg@20m --json
# the threat's text, from the library (issue 53): TNT, another explosive in free air, a
# standoff far enough for the triangle's note
run threat-text threat 100kg@20m
run threat-c4-text threat 5kg-C4@3m --burst free-air
run threat-far-text threat 1kg@200m
run design design --foam sigma0=0.384MPa,eps_d=0.70,rho=384 --structure k=5.38e8,m=193.53,yc=10mm \
  --threat 5kg-C4@3m --json
run design-pi design pi --pulse friedlander --tau 0.1,1,10 --json
run study study studies/cladding.toml --no-cache --json
run twin twin $F/campaign.toml o/twin --json
run shpb shpb fixtures/shpb/al-foam-351.csv --bar AL20 --specimen 10mm:15mm --json
run shpb-text shpb fixtures/shpb/al-foam-351.csv --bar AL20 --specimen 10mm:15mm --density 351kg/m3 --out o/bar --report o/bar-page
run shpb-record-specimen shpb fixtures/shpb/al-foam-351.csv --bar AL20 --align-bound auto --method three-wave
run verify verify --json
# bad input: each names what was wrong, exit 2
run bad-missing info no-such-file.h5
run bad-not-record info fixtures/README.md
run bad-unit model rppl --material cement-384 --length 150furlong --load friedlander:1.1MPa:5ms:1.2
run bad-material model rppl --material cheese --length 150mm --load friedlander:1.1MPa:5ms:1.2
run bad-load model fv --material cement-384 --length 100mm --cells 100 --load friedlander:-2MPa:6ms --t-end 8ms
run bad-cells model fv --material cement-384 --length 100mm --cells 1 --load friedlander:2MPa:6ms:1.5 --t-end 8ms
run bad-work model fv --material cement-384 --length 100mm --cells 20000 --load friedlander:2MPa:6ms:1.5 --t-end 2s
# the models' words, read by the resolver (issue 53): each refusal as the command gave it
run model-rppl-own model rppl --rho 60 --sigma0 3.27MPa --eps-d 0.5 --length 0.25m --load triangle:6MPa:1.1ms
run model-rppl-text model rppl --material cement-384 --length 100mm --load friedlander:1.1MPa:5ms:1.2
run model-rppl-rigid model rppl --material cement-384 --load friedlander:0.1MPa:5ms:1.2
run bad-rppl-sigma0 model rppl --rho 60 --eps-d 0.5 --load triangle:6MPa:1.1ms
run bad-rppl-rho model rppl --rho 6e5 --load triangle:6MPa:1.1ms
run bad-fv-both model fv --material cement-384 --length 100mm --cells 50 --load step:1MPa --impactor 320kg/m2:52.6m/s --t-end 1ms
run bad-fv-neither model fv --material cement-384 --length 100mm --cells 50 --t-end 1ms
run bad-fv-impactor model fv --material cement-384 --length 100mm --cells 50 --impactor 320kg/m2 --t-end 1ms
run bad-fv-impactor-unit model fv --material cement-384 --length 100mm --cells 50 --impactor 3kg:5m/s --t-end 1ms
run bad-fv-crushed model fv --material cement-384 --length 100mm --cells 50 --load step:1MPa --tensile-strength none --crushed-strain 0.1 --t-end 1ms
run bad-fv-length model fv --material cement-384 --length 100 --cells 50 --load step:1MPa --t-end 1ms
run bad-fv-tend model fv --material cement-384 --length 100mm --cells 50 --load step:1MPa --t-end 20
run bad-fv-profile model fv --material cement-384 --length 100mm --cells 50 --load step:1MPa --t-end 1ms --profiles 0.5ms,2parsec
run bad-fv-scheme model fv --material cement-384 --length 100mm --cells 50 --load step:1MPa --t-end 1ms --scheme muscl
run bad-fv-boundary model fv --material cement-384 --length 100mm --cells 50 --load step:1MPa --t-end 1ms --boundary spring
run bad-fv-bond model fv --material cement-384 --length 100mm --cells 50 --load step:1MPa --t-end 1ms --bond 5GPa
run fv-impactor-text model fv --material al-foam-351 --length 0.2m --cells 100 --impactor 320kg/m2:52.6m/s --t-end 1ms
run fv-tension-text model fv --material cement-384 --length 100mm --cells 100 --load friedlander:2MPa:6ms:1.5 --boundary elastic:2700kg/m3:5100m/s --t-end 20ms --tensile-strength 80kPa --bond 50kPa
run fv-auto-text model fv --material cement-384 --length 100mm --cells auto:5% --load friedlander:2MPa:6ms:1.5 --t-end 8ms --initial-stress 0.1MPa
run bad-window reduce $F/F384-L200.mcap --factor 6.13e5 --window 3furlong
run bad-factor reduce $F/F384-L200.mcap --factor -1
run bad-calibration reduce $F/F384-L200.mcap --calibration nope
run bad-campaign campaign no-such-dir
# the resolver's refusals, each front end's input as it spells it (and the order of checks)
run bad-models reduce $F/F384-L200.mcap --factor 6.13e5 --models rppl,fvx
run bad-reduce-cells reduce $F/F384-L200.mcap --factor 6.13e5 --models fv --cells 7
run bad-uncertainty reduce $F/F384-L200.mcap --factor 6.13e5 --models none --uncertainty mc:5
run bad-format reduce $F/F384-L200.mcap --factor 6.13e5 --models none --report o/bad-r --format gif
run bad-reduce-threat reduce $F/F384-L200.mcap --factor 6.13e5 --models none --threat 100kg@-20m
run bad-both-calibrations reduce $F/F384-L200.mcap --factor 6.13e5 --calibration R1/2026-11-16
run bad-two-wrong reduce $F/F384-L200.mcap --factor 6.13e5 --window 3furlong --models fvx
run bad-same-shot reduce $F/F384-L200.mcap $F/F384-L200.mcap --factor 6.13e5 --models none
run bad-apart reduce $F/F384-L200.mcap --factor 6.13e5 --models none --out o/same --report o/same/r
run bad-campaign-tolerance campaign $F --factor 6.13e5 --models none --blast-tolerance 1
run bad-campaign-models campaign $F --factor 6.13e5 --models fvx
run bad-campaign-window campaign $F --factor 6.13e5 --models none --window -1us
run bad-pipeline-window run pipelines/campaign.toml --set condition.window=nonsense --explain
run bad-pipeline-tolerance run pipelines/campaign.toml --set analyse.blast_tolerance=1 --explain
run bad-tube tube --driver helium:-10bar:1.3m --driven air:1bar:3.3m
run bad-match tube --match 1.1MPa --driver helium:60bar:1m --driven air:1bar:3.3m
# the tube's words, read by the resolver (issue 53), its texts from the library
run tube-text tube --driver helium:10bar:1.3m --driven air:1bar:3.3m --cells 400 --t-end 8ms --gauge P1:0mm --gauge P3:100mm
run tube-match tube --match 0.5MPa:0.8kPa.s --driver helium:60bar:1m --driven air:1bar:3.3m --cells 200
run tube-match-json tube --match 0.5MPa:0.8kPa.s --driver helium:60bar:1m --driven air:1bar:3.3m --cells 200 --json
run bad-match-reach tube --match 20MPa:2.7kPa.s --driver helium:60bar:1m --driven air:1bar:3.3m --cells 200
run bad-match-window tube --match 0.5MPa:0.8kPa.s --driver helium:60bar:1m --driven air:1bar:3.3m --t-end 5ms
run bad-gauge-form tube --driver helium:10bar:1.3m --driven air:1bar:3.3m --cells 200 --gauge P1
run bad-gauge-out tube --driver helium:10bar:1.3m --driven air:1bar:3.3m --cells 200 --gauge P1:5m
run bad-gauge-unit tube --driver helium:10bar:1.3m --driven air:1bar:3.3m --cells 200 --gauge P1:5parsec
run bad-tube-rate tube --driver helium:10bar:1.3m --driven air:1bar:3.3m --cells 200 --t-end 1ms --rate 1kHz
run bad-tube-tend tube --driver helium:10bar:1.3m --driven air:1bar:3.3m --cells 200 --t-end 20
run bad-threat threat 100kg@-20m
run bad-design design --foam sigma0=0.384MPa --structure k=5.38e8,m=193.53,yc=10mm --blast 1MPa:1kPa.s
run bad-convert convert fixtures/foundation/S001.csv o/S001.xyz
run bad-import import fixtures/external-daq/CaMa_SHPB_003_Ti25_40b_Al12b_0_001.txt o/x.h5 --rename A9=SG1
run import-german import fixtures/foreign/daq-german-head.txt o/german.mcap
run import-joined import fixtures/foreign/tek-CH1.csv fixtures/foreign/tek-CH2.csv fixtures/foreign/tek-CH3.csv fixtures/foreign/tek-CH4.csv o/tek.h5
run import-german-json import fixtures/foreign/daq-german-head.txt o/german.h5 --json
run bad-import-over import fixtures/foundation/S001.csv fixtures/foundation/S001.csv
run bad-import-folder import fixtures/foundation/S001.csv o
run bad-import-layout-first import fixtures/foundation/S001.csv o/x.xyz --rename A1
run bad-convert-over convert fixtures/foundation/S001.csv fixtures/foundation/S001.csv
run bad-filter-over filter fixtures/foundation/S001.h5 fixtures/foundation/S001.h5 --factor 6.13e5
run bad-import-pair import fixtures/external-daq/CaMa_SHPB_003_Ti25_40b_Al12b_0_001.txt o/x.h5 --rename A1
run bad-import-trigger import fixtures/external-daq/CaMa_SHPB_003_Ti25_40b_Al12b_0_001.txt o/x.h5 --set trigger_sample=1.5
run bad-import-key import fixtures/external-daq/CaMa_SHPB_003_Ti25_40b_Al12b_0_001.txt o/x.h5 --set channel.A1=1
run bad-import-channel import fixtures/external-daq/CaMa_SHPB_003_Ti25_40b_Al12b_0_001.txt o/x.h5 --rename A1=SG1 --set channel.A1.kind=strain
run bad-import-rate import fixtures/external-daq/CaMa_SHPB_003_Ti25_40b_Al12b_0_001.txt o/x.h5 --resample 3furlong
run import-kpa import fixtures/foreign/pandas-kpa.csv o/kpa.mcap --set channel.P1.sensitivity_pa_per_v=1 --set rod_id=R1 --json
run bad-pipeline run pipelines/README.md
run bad-study study fixtures/README.md
run bad-shpb shpb fixtures/shpb/al-foam-351.csv --bar NOBAR
run bad-shpb-mode shpb fixtures/shpb/al-foam-351.csv --bar AL20 --specimen 10mm:15mm --mode twist
run bad-shpb-method shpb fixtures/shpb/al-foam-351.csv --bar AL20 --specimen 10mm:15mm --method four-wave
run bad-shpb-dispersion shpb fixtures/shpb/al-foam-351.csv --bar AL20 --specimen 10mm:15mm --dispersion rayleigh
run bad-shpb-align shpb fixtures/shpb/al-foam-351.csv --bar AL20 --specimen 10mm:15mm --align-bound soon
run bad-shpb-specimen shpb fixtures/shpb/al-foam-351.csv --bar AL20 --specimen 10mm
run bad-shpb-length shpb fixtures/shpb/al-foam-351.csv --bar AL20 --specimen 0mm:15mm
run bad-shpb-unit shpb fixtures/shpb/al-foam-351.csv --bar AL20 --specimen 10furlong:15mm
run bad-shpb-density shpb fixtures/shpb/al-foam-351.csv --bar AL20 --specimen 10mm:15mm --density 3furlong
run bad-shpb-no-specimen shpb fixtures/foundation/S001.csv --bar AL20
run bad-twin twin fixtures/README.md o/t
run bad-flag reduce --no-such-flag
# failures of the run or the machine, exit 1
run fail-out-under-file reduce $F/F384-L300.h5 --factor 6.13e5 --models none --out fixtures/README.md/x
run fail-full convert fixtures/foundation/S001.csv /dev/full
run fail-verify-none verify --only no-such-case
echo "$n commands into $out"
