#!/usr/bin/env bash
# Sets up everything (scripts/setup.sh), checks formatting, then runs every test through ctest.
# Extra arguments go to ctest (e.g. -L unit, -R Pose2). The Slurm test (label cluster) is left out
# of the ctest call and run after the smoke test instead, comparing with the smoke run's results.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/setup.sh
bash scripts/format.sh --check
export QT_QPA_PLATFORM=offscreen
ctest --test-dir build --output-on-failure -j"${TOPONAV_JOBS:-2}" -LE cluster "$@"

# Smoke test of the experiment pipeline: the quick preset end to end, every output present.
smoke="$(mktemp -d)"
trap 'rm -rf "$smoke"' EXIT
LP_NUM_THREADS=1 build/app/toponav experiment --preset quick --out "$smoke" --jobs 2
for f in experiment.json results.csv table.md table.tex success.png success.pdf actions.png \
  actions.pdf episode.png episode.pdf cells/full__1__s1/done.json \
  cells/full__1__s1/policy.json cells/full__1__s1/learning_curve.csv \
  cells/random-macro__1__s1/episodes.jsonl; do
  [[ -s "$smoke/$f" ]] || { echo "test.sh: experiment smoke test: $f missing" >&2; exit 1; }
done
echo "test.sh: experiment smoke test passed"

# Slurm: the quick preset through a private single-node cluster must equal the smoke run.
bash scripts/cluster_test.sh --toponav build/app/toponav "$smoke"
