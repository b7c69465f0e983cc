#!/usr/bin/env bash
# A stratified sample through a batch backend equals a local `campaign run` of the same sample, row
# for row (timing columns aside), with the same merge exit code.
#   sample_equivalence.sh slurm|parallel CAMPAIGN_BIN CAMPAIGN_FILE SAMPLE WORK_DIR
# Exit 77 (ctest SKIP_RETURN_CODE) when the campaign executable is not built yet or Slurm cannot start
# (exit 1 instead with FSVF_REQUIRE_SLURM=1, as CI sets it).
set -euo pipefail
backend=$1 bin=$2 plan=$3 sample=$4 work=$5
repo=$(cd "$(dirname "$0")/../.." && pwd)
[ -x "$bin" ] || { echo "sample_equivalence: SKIP: $bin not built"; exit 77; }
rm -rf "$work"; mkdir -p "$work"
export FSVF_CAMPAIGN_BIN=$bin
started=0
if [ "$backend" = slurm ]; then
  # Its own Slurm (state folder and ports) so that a developer's slurm-local is left alone.
  export FSVF_SLURM_DIR=$work/slurm-state FSVF_SLURM_PORT=${FSVF_SLURM_PORT:-6827} FSVF_POLL_S=1
  if ! "$repo/scripts/slurm-local" up; then
    "$repo/scripts/slurm-local" down || true
    # CI sets FSVF_REQUIRE_SLURM=1: there the Slurm sample is a requirement, not an option.
    if [ "${FSVF_REQUIRE_SLURM:-0}" = 1 ]; then echo "sample_equivalence: FAIL: Slurm could not start"; exit 1; fi
    echo "sample_equivalence: SKIP: Slurm could not start here"; exit 77
  fi
  started=1
  eval "$("$repo/scripts/slurm-local" env)"
fi
cleanup() { [ $started -eq 0 ] || "$repo/scripts/slurm-local" down; }
trap cleanup EXIT

local_rc=0
"$bin" plan --campaign "$plan" --out "$work/local" > "$work/local_plan.txt" 2>&1 || local_rc=$?
"$bin" run --campaign "$plan" --out "$work/local" --sample "$sample" --jobs 2 > "$work/local_run.txt" 2>&1 || local_rc=$?
"$bin" merge --out "$work/local" > "$work/local_merge.txt" 2>&1 || local_rc=$?
echo "sample_equivalence: local run: merge exit $local_rc"
backend_rc=0
if [ "$backend" = slurm ]; then
  "$repo/scripts/campaign-slurm" --campaign "$plan" --out "$work/batch" --shards 3 --sample "$sample" --no-report || backend_rc=$?
else
  "$repo/scripts/campaign-parallel" --campaign "$plan" --out "$work/batch" --shards 3 --sample "$sample" --no-report || backend_rc=$?
fi
echo "sample_equivalence: $backend: merge exit $backend_rc"
rc=0
"$bin" diff "$work/local" "$work/batch" --json "$work/diff.json" || rc=1  # timing and paths aside
[ "$local_rc" = "$backend_rc" ] || { echo "sample_equivalence: FAIL exit codes differ ($local_rc local, $backend_rc $backend)"; rc=1; }
[ "$backend_rc" != 2 ] && [ "$backend_rc" != 3 ] || { echo "sample_equivalence: FAIL $backend exit $backend_rc (bad input or facility fault)"; rc=1; }
exit $rc
