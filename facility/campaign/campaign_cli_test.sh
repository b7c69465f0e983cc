#!/usr/bin/env bash
# ctest campaign:cli: a stratified 18-row campaign (every class x variant x vehicle) run end to end
# through build/bin/campaign: an injected crash, an injected hang (timeout) and a corrupt result file
# become errored rows with their reasons; planned = passed + failed + errored; --resume reruns only
# the rows without a valid result; rerun gives the bit-identical digest and writes the row's run folder
# with its plots; campaign diff finds no difference against a copy with other timing and names the
# rows of another campaign seed.
#   campaign_cli_test.sh BIN_DIR WORK_DIR
set -euo pipefail
bin=$1; out=$2/campaign_cli
mkdir -p "$2"  # a fresh build tree has no test_work/ yet
rm -rf "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
py() { /usr/bin/python3 -c "import json,sys; s=json.load(open('$out/summary.json')); $1"; }
crash=1D-nominal-single-0000 hang=3D-nominal-triple-0000 corrupt=1D-robust-triple-0000

rc=0
"$bin/campaign" run --campaign config/campaigns/test_plan.yaml --out "$out" --sample 1 --jobs 2 \
  --timeout-s 8 --inject-crash $crash --inject-hang $hang --no-failure-folders > "$out.log" 2>&1 || rc=$?
[ $rc -eq 3 ] || fail "run with errored rows must exit 3, got $rc"
py "assert s['planned'] == 18 and s['planned'] == s['passed'] + s['failed'] + s['errored'] and s['reconciled'], s"
py "r={f['id']: f['reason'] for f in s['failures']}; assert 'signal 11' in r['$crash'], r; assert 'timeout' in r['$hang'], r"
py "assert s['errored'] == 2, s['errored']"
grep -q "^$crash,1D,nominal,single,.*,errored," "$out/runs.csv" || fail "crash row not errored in runs.csv"
[ "$(grep -c '<testcase ' "$out/junit.xml")" -eq 18 ] || fail "junit.xml must hold 18 testcases"
# The braking certificate's columns and the cannot_brake coverage counts.
head -1 "$out/runs.csv" | grep -q ',d\..*,fault_t_s,fault_h_m,fault_v_up_mps,fault_twr,braking_bound_mps,braking_soft_at_m$' \
  || fail "runs.csv lacks the braking-bound columns"
py "c=s['coverage']['cannot_brake']; assert set(c) == {'declared_certified', 'declared_not_certified', 'certified_not_declared'}, c"

# A corrupt result file is an errored row with its reason.
echo '{"id": "broken' > "$out/results/$corrupt.json"
rc=0; "$bin/campaign" merge --out "$out" > /dev/null || rc=$?
[ $rc -eq 3 ] || fail "merge with a corrupt result must exit 3, got $rc"
py "r={f['id']: f['reason'] for f in s['failures']}; assert 'corrupt result file' in r['$corrupt'], r"

# --resume: finished rows are not flown again (their files untouched), the errored ones are.
keep=$(ls "$out/results" | grep -v -e $crash -e $hang -e $corrupt | head -1)
before=$(stat -c %Y.%s "$out/results/$keep"); sleep 1.1
rc=0; "$bin/campaign" run --campaign config/campaigns/test_plan.yaml --out "$out" --sample 1 --jobs 2 --resume \
  --no-failure-folders > "$out.resume.log" 2>&1 || rc=$?
[ "$(stat -c %Y.%s "$out/results/$keep")" = "$before" ] || fail "--resume reran the finished row $keep"
grep -q "ran 3 of 18 rows (15 skipped by --resume)" "$out.resume.log" || fail "--resume: $(tail -3 "$out.resume.log")"
py "assert s['errored'] == 0 and s['planned'] == s['passed'] + s['failed'], s"

# Results merged without the run's own record (run.json: copied from elsewhere, or lost): the run's
# time, rate and job count are not known, so null (they were 0).
cp "$out/run.json" "$out/run.json.keep" && rm "$out/run.json"
"$bin/campaign" merge --out "$out" > /dev/null || true
py "assert s['wall_time_s'] is None and s['scenarios_per_s'] is None and s['jobs'] is None, (s['wall_time_s'], s['jobs'])"
mv "$out/run.json.keep" "$out/run.json"
"$bin/campaign" merge --out "$out" > /dev/null || true
py "assert s['wall_time_s'] > 0 and s['scenarios_per_s'] > 0 and s['jobs'] == 2, (s['wall_time_s'], s['jobs'])"

# rerun: the same digest, bit for bit.
id=$(/usr/bin/python3 -c "import csv; print(next(r['id'] for r in csv.DictReader(open('$out/runs.csv')) if r['status'] != 'errored'))")
rc=0; "$bin/campaign" rerun "$id" --out "$out" > "$out.rerun.log" || rc=$?
grep -q "bit-identical" "$out.rerun.log" || fail "rerun $id: $(cat "$out.rerun.log")"
[ $rc -ne 3 ] || fail "rerun exit 3"
# ... into the run folder the report links to, with its plots, titled with the row.
for f in summary.json log.csv flight_log.csv events.csv trajectory.png timeseries.png; do
  [ -s "$out/runs/$id/$f" ] || fail "rerun $id wrote no runs/$id/$f"
done
/usr/bin/python3 -c "import json,sys; s=json.load(open('$out/runs/$id/summary.json')); sys.exit(0 if s['details']['campaign']['id'] == '$id' else 1)" \
  || fail "runs/$id/summary.json does not name its row"
grep -q "^run folder: $out/runs/$id " "$out.rerun.log" || fail "rerun does not say where its run folder is"
rc=0; "$bin/campaign" rerun "$id" --out "$out" --to "$out/elsewhere" > /dev/null || rc=$?
[ -s "$out/elsewhere/timeseries.png" ] || fail "rerun --to wrote no run folder"

# campaign diff: the same folder against a copy of itself (its timing changed) is identical; the same
# sample at another campaign seed names the changed rows (exit 1).
cp -r "$out" "$out.copy"
sed -i 's/,0\.[0-9]*,fes,/,9.99,fes,/' "$out.copy/runs.csv"  # wall_s of every row
rc=0; "$bin/campaign" diff "$out" "$out.copy" > "$out.diff.log" || rc=$?
[ $rc -eq 0 ] && grep -q "^identical" "$out.diff.log" || fail "diff of a folder with its copy: exit $rc: $(tail -3 "$out.diff.log")"
sed -e 's/^seed: 1$/seed: 2/' -e "s|: \.\./vehicles/|: $PWD/config/vehicles/|" \
    -e "s|base: bases/|base: $PWD/config/campaigns/bases/|" config/campaigns/test_plan.yaml > "$2/test_plan_seed2.yaml"
rm -rf "$out.seed2"
"$bin/campaign" run --campaign "$2/test_plan_seed2.yaml" --out "$out.seed2" --sample 1 --jobs 2 > "$out.seed2.log" 2>&1 || true
rc=0; "$bin/campaign" diff "$out" "$out.seed2" --json "$out.diff.json" > "$out.diff.log" || rc=$?
[ $rc -eq 1 ] || fail "diff of two seeds: exit $rc (want 1): $(tail -3 "$out.diff.log")"
/usr/bin/python3 -c "
import json, sys
d = json.load(open('$out.diff.json'))
seeds = sum(1 for r in d['changed'] if 'seed' in r['changes'])
sys.exit(0 if d['matched'] == 18 and seeds == 18 else 1)" || fail "diff of two seeds: $(head -3 "$out.diff.log")"
# ... and in the report of the second seed against the first.
"$bin/campaign" report --out "$out.seed2" --baseline "$out" --failure-folders 0 > /dev/null 2>&1 || fail "report --baseline"
grep -q "Changes against $out" "$out.seed2/report/index.html" || fail "the report shows no changes against its baseline"

# A folder holds one selection: another --sample into it is refused (planned would silently shrink),
# and a folder of other files is no campaign folder.
rc=0; "$bin/campaign" run --campaign config/campaigns/test_plan.yaml --out "$out" --ids 1D-nominal-single-0001 > "$out.sel.log" 2>&1 || rc=$?
[ $rc -eq 2 ] && grep -q "holds a run of another selection (18 rows; this one has" "$out.sel.log" \
  || fail "another selection into the folder: exit $rc: $(cat "$out.sel.log")"
mkdir -p "$out.other" && echo x > "$out.other/notes.txt"
rc=0; "$bin/campaign" run --campaign config/campaigns/test_plan.yaml --out "$out.other" --sample 1 > "$out.other.log" 2>&1 || rc=$?
[ $rc -eq 2 ] && grep -q "holds other files ('notes.txt')" "$out.other.log" || fail "a folder of other files: exit $rc: $(cat "$out.other.log")"
[ -f "$out.other/notes.txt" ] && [ ! -f "$out.other/manifest.csv" ] || fail "the folder of other files was written into"
# What another shard planning into the folder at the same moment leaves there before its manifest
# (the --out probe, a manifest being written) is not "other files" (a concurrent plan was refused so).
rm -rf "$out.shard"; mkdir -p "$out.shard" && touch "$out.shard/.fsvf_probe_Zfi9SN" "$out.shard/manifest.csv.tmp.4242"
rc=0; "$bin/campaign" plan --campaign config/campaigns/test_plan.yaml --out "$out.shard" > "$out.shard.log" 2>&1 || rc=$?
[ $rc -eq 0 ] && [ -f "$out.shard/manifest.csv" ] || fail "a folder with a concurrent shard's files: exit $rc: $(cat "$out.shard.log")"
# Shards sharing a folder re-plan it at the same time (campaign-parallel, Slurm arrays): eight
# concurrent plans into one folder all succeed (a shared manifest.csv.tmp lost the rename in CI).
pids=()
for i in 1 2 3 4 5 6 7 8; do
  "$bin/campaign" plan --campaign config/campaigns/test_plan.yaml --out "$out/concurrent" > "$out.plan_$i.log" 2>&1 &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p" || fail "concurrent campaign plan: $(cat "$out".plan_*.log | grep -m1 -i 'cannot')"; done
echo "campaign cli: ok"
