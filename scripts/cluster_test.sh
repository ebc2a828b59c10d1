#!/usr/bin/env bash
# Integration test of `toponav experiment --slurm` / `--collect` (docs/cluster.md): starts a real
# single-node Slurm (munged, slurmctld, slurmd from Debian's munge + slurm-wlm) configured in a
# temporary folder on loopback, runs the quick preset through --slurm, collects it and checks that
# results.csv equals a local run's, wall times aside.
#   scripts/cluster_test.sh [--toponav EXE] [LOCAL_DIR]
# LOCAL_DIR: a finished local `experiment --preset quick` directory (scripts/test.sh passes its
# smoke run); without it the local run is made here (--jobs 2). Exits 0 with "cluster test
# skipped: <why>" where Slurm cannot be installed. Leaves no daemon running and no file outside
# its temporary folder (apart from the installed packages).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
exe="$root/build/app/toponav"
local_dir=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --toponav) exe="$2"; shift 2 ;;
    *) local_dir="$1"; shift ;;
  esac
done
say() { echo "cluster_test: $*"; }
skip() { echo "cluster test skipped: $*"; exit 0; }
fail() { echo "cluster_test: FAILED: $*" >&2; exit 1; }
[[ -x "$exe" ]] || fail "no toponav binary at $exe (build it first)"
exe="$(readlink -f "$exe")"
start_s=$SECONDS

# --- Slurm and munge: install if missing --------------------------------------------------------
need=()
for b in slurmctld slurmd sbatch squeue sinfo scancel scontrol munged mungekey; do
  command -v "$b" >/dev/null 2>&1 || PATH="$PATH:/usr/sbin" command -v "$b" >/dev/null 2>&1 ||
    need+=("$b")
done
export PATH="$PATH:/usr/sbin"
if [[ ${#need[@]} -gt 0 ]]; then
  if [[ $(id -u) -eq 0 ]]; then sudo=()
  elif command -v sudo >/dev/null && sudo -n true 2>/dev/null; then sudo=(sudo -n)
  else skip "slurm-wlm / munge missing (${need[*]}) and neither root nor password-less sudo"; fi
  command -v apt-get >/dev/null || skip "slurm-wlm / munge missing and no apt-get"
  say "installing slurm-wlm munge (missing: ${need[*]})"
  # Keep the packages' own services from starting (they would use /etc): policy-rc.d says no.
  made_policy=0
  if [[ ! -e /usr/sbin/policy-rc.d ]]; then
    printf '#!/bin/sh\nexit 101\n' | "${sudo[@]}" tee /usr/sbin/policy-rc.d >/dev/null
    "${sudo[@]}" chmod +x /usr/sbin/policy-rc.d
    made_policy=1
  fi
  install() {
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y --no-install-recommends \
      slurm-wlm munge >/dev/null 2>&1
  }
  ok=1
  install || { "${sudo[@]}" apt-get update >/dev/null 2>&1 && install; } || ok=0
  [[ $made_policy -eq 1 ]] && "${sudo[@]}" rm -f /usr/sbin/policy-rc.d
  [[ $ok -eq 1 ]] || skip "apt-get install slurm-wlm munge failed"
fi
# The daemons run as the current user; slurmd must be root to start jobs as their user.
[[ $(id -u) -eq 0 ]] || skip "slurmd needs root here (it runs jobs as their owner); run as root"

# --- a private Slurm in a temporary folder ------------------------------------------------------
T="$(mktemp -d /tmp/toponav-cluster.XXXXXX)"
chmod 700 "$T"
pids=()
cleanup() {
  set +e
  if [[ -f "$T/slurm.conf" ]]; then
    SLURM_CONF="$T/slurm.conf" scancel --quiet --user="$(id -un)" 2>/dev/null
  fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2>/dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null
  done
  # slurmstepd of a cancelled task may linger briefly: end those of this cluster only
  for p in $(pgrep -x slurmstepd 2>/dev/null); do
    grep -qs "$T" "/proc/$p/environ" "/proc/$p/cmdline" && kill -9 "$p" 2>/dev/null
  done
  rm -rf "$T"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

mkdir -p "$T"/{munge,state,spool,log}
chmod 700 "$T/munge"
mungekey --create --keyfile "$T/munge/munge.key" >/dev/null 2>&1 ||
  { dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none; }
chmod 400 "$T/munge/munge.key"
munged --force --key-file "$T/munge/munge.key" --socket "$T/munge/munge.socket" \
  --pid-file "$T/munge/munged.pid" --log-file "$T/munge/munged.log" \
  --seed-file "$T/munge/munged.seed" || fail "munged did not start (see above)"
for _ in $(seq 50); do [[ -s "$T/munge/munged.pid" ]] && break; sleep 0.1; done
pids+=("$(cat "$T/munge/munged.pid")")
[[ -S "$T/munge/munge.socket" ]] || fail "munged made no socket: $(cat "$T/munge/munged.log")"

# Free ports for slurmctld and slurmd (a second cluster on the machine must not collide).
port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'
}
ctld_port=$(port)
slurmd_port=$(port)
user="$(id -un)"
cat >"$T/slurm.conf" <<EOF
ClusterName=toponav-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge/munge.socket
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool/%n
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd-%n.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd-%n.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
# Bind to the configured (loopback) addresses instead of all interfaces.
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
ReturnToService=2
MailProg=/bin/true
SlurmctldTimeout=30
SlurmdTimeout=60
InactiveLimit=0
KillWait=5
NodeName=toponav1 NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=2 RealMemory=1000 State=UNKNOWN
PartitionName=test Nodes=toponav1 Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$T/slurm.conf"
slurmctld -D -i >"$T/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N toponav1 >"$T/log/slurmd.out" 2>&1 &
pids+=($!)
say "single-node Slurm in $T (slurmctld :$ctld_port, slurmd :$slurmd_port); waiting for the node"
idle=0
for _ in $(seq 120); do
  state="$(sinfo -h -N -n toponav1 -o %t 2>/dev/null || true)"
  [[ "$state" == idle* ]] && { idle=1; break; }
  for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null || break 2; done
  sleep 0.5
done
if [[ $idle -ne 1 ]]; then
  tail -n 20 "$T"/log/* >&2 || true
  fail "the Slurm node did not become idle (state '${state:-none}')"
fi
say "node idle after $((SECONDS - start_s)) s"

# --- the quick preset through Slurm -------------------------------------------------------------
out="$T/slurm-run"
"$exe" experiment --preset quick --out "$out" --slurm --time 30 | tee "$T/submit.txt"
job="$(sed -n 's/^submitted job \([0-9]*\).*/\1/p' "$T/submit.txt")"
[[ -n "$job" ]] || fail "no job id in the --slurm output"
grep -q "\"jobId\": \"$job\"" "$out/slurm/jobs.json" || fail "jobs.json does not record job $job"
grep -q -- "--array=0-1" "$out/slurm/array-0.sbatch" || fail "array-0.sbatch is not an array 0-1"
slurm_s=$SECONDS
# Waits until squeue no longer lists job $1 (at most 30 min).
wait_job() {
  for _ in $(seq 1800); do
    [[ -z "$(squeue -h -j "$1" 2>/dev/null)" ]] && return 0
    sleep 1
  done
  fail "job $1 still queued after 30 min"
}
wait_job "$job"
say "job $job done in $((SECONDS - slurm_s)) s"
collect_rc=0
"$exe" experiment --collect "$out" --no-figures >"$T/collect.txt" 2>&1 || collect_rc=$?
cat "$T/collect.txt"
if [[ $collect_rc -ne 0 ]]; then
  tail -n 20 "$out"/logs/slurm-*.log >&2
  fail "--collect exited $collect_rc"
fi
# A second --slurm finds nothing left to submit.
"$exe" experiment --out "$out" --slurm --time 30 | grep -q "cells finished" ||
  fail "--slurm on a finished directory submitted again"
# A lost cell: --collect names it with its log and fails; resubmitted alone, it comes back.
redo=random-macro__1__s1
rm "$out/cells/$redo/done.json"
if "$exe" experiment --collect "$out" --no-figures >"$T/collect2.txt" 2>&1; then
  fail "--collect with $redo unfinished exited 0"
fi
sed -n '/^collect:/,/^|/p' "$T/collect2.txt" | sed '$d'
grep -q "$redo: job ${job}_1" "$T/collect2.txt" && grep -q "slurm-${job}_1.log" "$T/collect2.txt" ||
  { cat "$T/collect2.txt"; fail "--collect did not name $redo's job and log"; }
"$exe" experiment --out "$out" --slurm --time 30 --cell "$redo" | tee "$T/submit2.txt"
job2="$(sed -n 's/^submitted job \([0-9]*\).*/\1/p' "$T/submit2.txt")"
[[ -n "$job2" ]] && grep -q -- "--array=0-0" "$out/slurm/array-1.sbatch" &&
  [[ "$(cat "$out/slurm/cells-1.txt")" == "$redo" ]] || fail "the resubmission is not $redo alone"
wait_job "$job2"
"$exe" experiment --collect "$out" --no-figures >"$T/collect3.txt" 2>&1 ||
  { cat "$T/collect3.txt"; fail "--collect after the resubmission"; }
say "resubmitted $redo alone (job $job2) and collected again"
# A cell still in the queue is not submitted twice: on a drained node its task stays pending.
rm "$out/cells/$redo/done.json"
scontrol update NodeName=toponav1 State=DRAIN Reason=toponav-test
"$exe" experiment --out "$out" --slurm --time 30 --cell "$redo" >"$T/submit3.txt"
job3="$(sed -n 's/^submitted job \([0-9]*\).*/\1/p' "$T/submit3.txt")"
[[ -n "$job3" ]] || { cat "$T/submit3.txt"; fail "no job id for the submission to the drained node"; }
"$exe" experiment --out "$out" --slurm --time 30 >"$T/submit4.txt" 2>&1 ||
  { cat "$T/submit4.txt"; fail "--slurm with a queued cell failed"; }
grep -q "$redo: job ${job3}_0 PENDING" "$T/submit4.txt" && grep -q "nothing to submit" "$T/submit4.txt" &&
  [[ ! -e "$out/slurm/array-3.sbatch" ]] ||
  { cat "$T/submit4.txt"; fail "--slurm submitted a cell still in the queue"; }
if "$exe" experiment --collect "$out" --no-figures >"$T/collect4.txt" 2>&1; then
  fail "--collect exited 0 with $redo still queued"
fi
grep -q "still in the queue: ${job3}_0 PENDING" "$T/collect4.txt" &&
  ! grep -q "resubmit alone" "$T/collect4.txt" ||
  { cat "$T/collect4.txt"; fail "--collect offered to resubmit a cell still in the queue"; }
scontrol update NodeName=toponav1 State=RESUME
wait_job "$job3"
"$exe" experiment --collect "$out" --no-figures >"$T/collect5.txt" 2>&1 ||
  { cat "$T/collect5.txt"; fail "--collect after the drained node resumed"; }
say "a queued cell (job $job3, pending on a drained node) was not submitted again"

# --- equality with a local run ------------------------------------------------------------------
if [[ -z "$local_dir" ]]; then
  local_dir="$T/local-run"
  say "local run for comparison (--jobs 2)"
  LP_NUM_THREADS=1 "$exe" experiment --preset quick --out "$local_dir" --jobs 2 --no-figures \
    >"$T/local.txt" 2>&1 || { cat "$T/local.txt"; fail "local quick run failed"; }
fi
cmp -s "$local_dir/experiment.json" "$out/experiment.json" ||
  fail "$local_dir holds another config than the Slurm run"
# results.csv: every column but the last, wall_seconds (see writeResultsCsv).
strip() { sed 's/,[^,]*$//' "$1"; }
if ! diff <(strip "$local_dir/results.csv") <(strip "$out/results.csv") >"$T/diff.txt"; then
  head -n 20 "$T/diff.txt" >&2
  fail "results.csv of the Slurm run differs from the local run"
fi
rows=$(($(wc -l <"$out/results.csv") - 1))
[[ $rows -gt 0 ]] || fail "results.csv has no episode rows"
# The trained weights too (policy.json's weightsHash), cell by cell.
hashes=0
for p in "$out"/cells/*/policy.json; do
  [[ -e "$p" ]] || continue
  cell="$(basename "$(dirname "$p")")"
  a="$(grep -o '"weightsHash": *"[^"]*"' "$p")"
  b="$(grep -o '"weightsHash": *"[^"]*"' "$local_dir/cells/$cell/policy.json" 2>/dev/null || true)"
  [[ -n "$a" && "$a" == "$b" ]] || fail "$cell: trained weights differ ($a vs ${b:-none})"
  hashes=$((hashes + 1))
done
say "PASSED: $rows episode rows of results.csv (all columns but wall_seconds) and $hashes policy" \
  "weight hash(es) equal the local run; $((SECONDS - start_s)) s in total"
