#!/bin/bash
# Time one criterion benchmark of two commits alternately on this machine, so a change's cost
# is measured against its parent under the same load (a shared 2-core machine drifts by 30%
# over an hour; alternating rounds cancel that).
#
#   bash benches/compare_commits.sh OLD_REV BENCH FILTER [ROUNDS]
#   bash benches/compare_commits.sh 112555b reduce "reduce/2s_6ch_models_none" 4
#
# OLD_REV is checked out into a worktree under ${TMPDIR:-/tmp} and built there with its own
# target folder (the first run takes a few minutes); the working tree is the new side.
set -euo pipefail
old_rev=$1; bench=$2; filter=$3; rounds=${4:-3}
root=$(cd "$(dirname "$0")/.." && pwd)
tmp=${TMPDIR:-/tmp}
wt="$tmp/blastlab-bench-$old_rev"
if [ ! -d "$wt" ]; then
  git -C "$root" worktree add --detach "$wt" "$old_rev" >/dev/null
fi
exe() { # the bench executable cargo builds in $1 with target folder $2
  (cd "$1" && CARGO_TARGET_DIR="$2" cargo bench --bench "$bench" --no-run --message-format=json 2>/dev/null) |
    grep -o '"executable":"[^"]*"' | tail -1 | cut -d'"' -f4
}
old_exe=$(exe "$wt" "$wt-target")
new_exe=$(exe "$root" "$root/target")
for r in $(seq "$rounds"); do
  for side in old new; do
    if [ "$side" = old ]; then e=$old_exe; d=$wt; else e=$new_exe; d=$root; fi
    (cd "$d" && "$e" --bench "$filter" --warm-up-time 1 --measurement-time 4 --noplot 2>&1) |
      grep -E "time:" | awk -v s="$side" -v r="$r" '{print "round " r ": " s " " $(NF-3) " " $(NF-2)}'
  done
done
