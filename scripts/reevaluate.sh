#!/usr/bin/env bash
# Re-evaluates the trained checkpoints of a finished experiment directory under another action-set
# rule, with no retraining: every cell's policy runs greedily on the cell's own report seeds
# (toponav episode --candidates RULE), and the result is an experiment directory of its own that
# `toponav experiment --tabulate DST --no-figures` turns into a table. Random-Macro cells are
# run again with the random policy. A cell already in DST is kept (resumable).
#   bash scripts/reevaluate.sh SRC DST [RULE [LIMIT]]
#   (RULE: not-arrived (default), not-chosen, all; LIMIT: not-arrived's give-up limit, default 2)
# Environment: TOPONAV (default build/app/toponav), JOBS (parallel cells, default 2), EPISODES
# (evaluation episodes per cell, default the cell's own), CELLS (a grep -E pattern on cell names).
# `toponav episode` places targets with today's defaults (runner.targets.keepPassages on), and
# DST/experiment.json says so.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
src="${1:?usage: reevaluate.sh SRC DST [RULE]}"
dst="${2:?usage: reevaluate.sh SRC DST [RULE]}"
rule="${3:-not-arrived}"
limit="${4:-2}"
toponav="${TOPONAV:-$root/build/app/toponav}"
[[ -f "$src/experiment.json" ]] || { echo "reevaluate.sh: $src/experiment.json missing" >&2; exit 1; }
field() {  # the first value of a top-level-ish JSON field (numbers or strings), from a file
  grep -m1 "\"$2\":" "$1" | sed -E 's/.*": *"?([^",]*)"?,?$/\1/'
}
evalSeed="$(field "$src/experiment.json" evalSeed)"
size="$(field "$src/experiment.json" imageSize)"
budget="$(grep -E '^  "stepBudget"' "$src/experiment.json" | sed -E 's/[^0-9]//g')"
mkdir -p "$dst/cells"
sed -E -e "s/\"rule\": \"[a-z-]+\"/\"rule\": \"$rule\"/" \
  -e "s/\"giveUpLimit\": [0-9]+/\"giveUpLimit\": $limit/" \
  -e "s/\"keepPassages\": false/\"keepPassages\": true/" "$src/experiment.json" >"$dst/experiment.json"
grep -q "\"rule\": \"$rule\"" "$dst/experiment.json" ||
  { echo "reevaluate.sh: $src/experiment.json names no trainer.candidates.rule" >&2; exit 1; }

one() {
  local cell="$1" name out
  name="$(basename "$cell")"
  out="$dst/cells/$name"
  [[ -f "$out/done.json" ]] && return 0
  rm -rf "$out"
  local cond task eps scene
  cond="$(field "$cell/cell.json" condition)"
  task="$(field "$cell/cell.json" task)"
  eps="${EPISODES:-$(field "$cell/cell.json" evalEpisodes)}"
  scene="$(field "$cell/cell.json" scene)"
  local policy="$cell" pose="$cond"
  # Random-Macro runs again too: today's placement may differ from the one it was run with.
  [[ "$cond" == random-macro ]] && policy=random pose=full
  local t0=$SECONDS
  LP_NUM_THREADS=1 "$toponav" episode --scene "$scene" --task "$task" --condition "$pose" \
    --policy "$policy" --candidates "$rule" --give-up-limit "$limit" --seed "$evalSeed" --episodes "$eps" --size "$size" \
    --budget "$budget" --out "$out" >/dev/null 2>"$out.log" || { echo "reevaluate.sh: $name failed, see $out.log" >&2; return 1; }
  sed -E "s/\"evalEpisodes\": [0-9]+/\"evalEpisodes\": $eps/" "$cell/cell.json" >"$out/cell.json"
  printf '{"cell": %s, "reevaluated": {"from": "%s", "candidates": "%s", "giveUpLimit": %s}, "times": {"evalSeconds": %d}}\n' \
    "$(tr -d '\n' <"$out/cell.json")" "$src" "$rule" "$limit" "$((SECONDS - t0))" >"$out/done.json"
  rm -f "$out.log"
  echo "reevaluate.sh: $name done in $((SECONDS - t0)) s"
}
export -f one field
export dst rule limit toponav evalSeed size budget src EPISODES
ls -d "$src"/cells/*/ | sed 's:/$::' | grep -E "${CELLS:-.}" | xargs -P "${JOBS:-2}" -I{} bash -c 'one "$@"' _ {}
"$toponav" experiment --tabulate --out "$dst" --no-figures
