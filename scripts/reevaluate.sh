#!/usr/bin/env bash
# Re-evaluates the trained checkpoints of a finished experiment directory under another action-set
# rule, with no retraining: every cell's policy runs greedily on the cell's own report seeds
# (toponav episode --candidates RULE), and the result is an experiment directory of its own that
# `toponav experiment --tabulate DST --no-figures` turns into a table. Random-Macro cells are
# copied (the random policy has no action-set rule). A cell already in DST is kept (resumable).
#   bash scripts/reevaluate.sh SRC DST [RULE [LIMIT]]
#   (RULE: not-arrived (default), not-chosen, all; LIMIT: not-arrived's give-up limit, default 2)
# Environment: TOPONAV (default build/app/toponav), JOBS (parallel cells, default 2).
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
  -e "s/\"giveUpLimit\": [0-9]+/\"giveUpLimit\": $limit/" "$src/experiment.json" >"$dst/experiment.json"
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
  eps="$(field "$cell/cell.json" evalEpisodes)"
  scene="$(field "$cell/cell.json" scene)"
  if [[ "$cond" == random-macro ]]; then
    mkdir -p "$out" && cp "$cell/cell.json" "$cell/episodes.jsonl" "$cell/done.json" "$out/"
    return 0
  fi
  local t0=$SECONDS
  LP_NUM_THREADS=1 "$toponav" episode --scene "$scene" --task "$task" --condition "$cond" \
    --policy "$cell" --candidates "$rule" --give-up-limit "$limit" --seed "$evalSeed" --episodes "$eps" --size "$size" \
    --budget "$budget" --out "$out" >/dev/null 2>"$out.log" || { echo "reevaluate.sh: $name failed, see $out.log" >&2; return 1; }
  cp "$cell/cell.json" "$out/"
  printf '{"cell": %s, "reevaluated": {"from": "%s", "candidates": "%s", "giveUpLimit": %s}, "times": {"evalSeconds": %d}}\n' \
    "$(tr -d '\n' <"$cell/cell.json")" "$src" "$rule" "$limit" "$((SECONDS - t0))" >"$out/done.json"
  rm -f "$out.log"
  echo "reevaluate.sh: $name done in $((SECONDS - t0)) s"
}
export -f one field
export dst rule limit toponav evalSeed size budget src
ls -d "$src"/cells/*/ | sed 's:/$::' | xargs -P "${JOBS:-2}" -I{} bash -c 'one "$@"' _ {}
"$toponav" experiment --tabulate --out "$dst" --no-figures
