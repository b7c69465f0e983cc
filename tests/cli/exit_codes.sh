#!/usr/bin/env bash
# The exit-code contract (docs/exit_codes.md) of every executable: bad flags, missing values, extra
# arguments, NaN/inf/negative numbers and unwritable outputs exit 2 with a message that names the
# option; --help and --version exit 0.
#   exit_codes.sh BUILD_DIR WORK_DIR
# Every executable the build defines (BUILD_DIR/modules.tsv) must have cases here, so a new tool
# cannot skip the contract. KNOWN_BREAKS are cases of files this test's owner does not own: they are
# run and must still fail as listed (strict: a fixed break fails the test until it leaves the list).
set -uo pipefail
build=$1 work=$2
bin=$build/bin
rm -rf "$work"; mkdir -p "$work"
M=config/missions/1d_nominal.yaml
C=config/campaigns/test_plan.yaml
NOWRITE=/proc/fsvf_cannot_create   # no file or folder can be created under /proc, even by root
KNOWN_BREAKS=()  # "TOOL ARGS" of a case that is known to break the table (none now)
fails=0 passes=0 n=0
declare -A covered
known() { local k; for k in "${KNOWN_BREAKS[@]}"; do [ "$k" = "$1" ] && return 0; done; return 1; }

# expect CODE NEEDLE TOOL ARGS...: TOOL is an executable of bin/ or a script path.
expect() {
  local want=$1 needle=$2 tool=$3; shift 3
  local exe=$tool; [[ $tool == */* ]] || exe=$bin/$tool
  covered[$(basename "$tool")]=1
  local rc=0 log=$work/case_$((++n)).txt
  FSVF_BIN_DIR=$bin timeout 60 "$exe" "$@" > "$log" 2>&1 < /dev/null || rc=$?
  local what="$(basename "$tool") $*"
  local good=1
  [ "$rc" -eq "$want" ] || good=0
  [ -z "$needle" ] || grep -qF -- "$needle" "$log" || good=0
  if known "$what"; then
    if [ $good = 1 ]; then echo "FAIL (fixed: remove from KNOWN_BREAKS) $what"; fails=$((fails + 1));
    else echo "known break: $what -> exit $rc: $(head -c 160 "$log" | tr '\n' ' ')"; fi
    return
  fi
  if [ $good = 1 ]; then
    passes=$((passes + 1))
  else
    fails=$((fails + 1))
    echo "FAIL $what: want exit $want${needle:+ naming '$needle'}, got exit $rc: $(head -c 300 "$log" | tr '\n' ' ')"
  fi
}

# usage TOOL [PREFIX...]: the checks every CLI11 executable gets (PREFIX: a subcommand).
usage() {
  local tool=$1; shift
  expect 2 "--no-such-flag" "$tool" "$@" --no-such-flag
  expect 2 "surplus_argument" "$tool" "$@" surplus_argument
  expect 0 "" "$tool" "$@" --help
}
# number TOOL OPTION "BAD VALUES" ARGS...: each bad value of OPTION exits 2 naming it.
number() {
  local tool=$1 opt=$2 bad=$3; shift 3
  local x; for x in $bad; do expect 2 "$opt" "$tool" "$@" "$opt" "$x"; done
}
missing() { local tool=$1; shift; expect 2 "${!#}" "$tool" "$@"; }  # the last argument lacks its value

o=$work/out
# fes
usage fes; expect 0 "fes 0." fes --version; missing fes --mission; missing fes --mission $M --out
number fes --solver-deadline-s "nan inf -inf x" --mission $M --out $o/fes
number fes --seed "-1 nan 1.5" --mission $M --out $o/fes
expect 2 "--out $NOWRITE/x" fes --mission $M --out $NOWRITE/x --no-plot
expect 2 "--out $M" fes --mission $M --out $M --no-plot     # a file is not a run folder
expect 2 "is a directory" fes --mission config --out $o/fes_dir --no-plot
# fes_bench
usage fes_bench; missing fes_bench --count; number fes_bench --count "nan inf -1 0" ; expect 2 "--out" fes_bench --out $NOWRITE/x.json
# vehicle_sim
usage vehicle_sim --mission $M; missing vehicle_sim --mission
for opt in --peer-timeout-s --handshake-timeout-s; do
  number vehicle_sim $opt "nan inf -1 0" --mission $M --link udp://127.0.0.1:1:2 --out $o/vs
done
expect 2 "--out $NOWRITE/x" vehicle_sim --mission $M --out $NOWRITE/x
expect 2 "--mode" vehicle_sim --mission $M --mode fast
# vehicle_sim_bench
usage vehicle_sim_bench; missing vehicle_sim_bench --duration
for opt in --duration --rtol --atol --nonlin-conv-coef; do number vehicle_sim_bench $opt "nan inf -1 0"; done
for opt in --repeats --max-nonlin-iters --max-order; do number vehicle_sim_bench $opt "nan -1 1.5"; done
expect 2 "--method" vehicle_sim_bench --method euler
expect 2 "--out" vehicle_sim_bench --out $NOWRITE/x.json
# flight_sw
usage flight_sw; missing flight_sw --mission
for opt in --peer-timeout-s --handshake-timeout-s; do
  number flight_sw $opt "nan inf -1 0" --mission $M --link udp://127.0.0.1:1:2 --out $o/fsw
done
expect 2 "--out $NOWRITE/x" flight_sw --mission $M --link udp://127.0.0.1:1:2 --out $NOWRITE/x
expect 2 "--link" flight_sw --mission $M --out $o/fsw                 # required: one of --link/--replay
# fsw_bench
usage fsw_bench; missing fsw_bench --duration
number fsw_bench --duration "nan inf -5 0"; number fsw_bench --deadline-s "nan inf"
# guidance_bench, guidance_plan
usage guidance_bench; missing guidance_bench --count
number guidance_bench --count "nan -1 0"; number guidance_bench --nodes "nan 2"
for opt in --replan-dt --deadline --warm-mu; do number guidance_bench $opt "nan inf -1"; done
expect 2 "--out" guidance_bench --out $NOWRITE/x.json
usage guidance_plan; missing guidance_plan --problem
expect 2 "No such file or directory" guidance_plan --problem $work/none.yaml
# link tools
usage link_icd; missing link_icd --check
usage link_ping; missing link_ping --link
number link_ping --count "nan -1 0"; number link_ping --rate "nan inf -1"; number link_ping --timeout "nan inf -1 0"
# svf_verdict
usage svf_verdict --mission $M --vehicle-run a --fsw-run b --out $o/v; missing svf_verdict --mission
expect 2 "--out" svf_verdict --mission $M --vehicle-run a --fsw-run b --out $NOWRITE/x
expect 2 "no such run folder" svf_verdict --mission $M --vehicle-run $work/none --fsw-run $work/none --out $o/v
# campaign (and its subcommands)
usage campaign plan --campaign $C --out $o/c; missing campaign plan --campaign
expect 2 "" campaign                                     # a subcommand is required
expect 2 "--out" campaign plan --campaign $C --out $NOWRITE/c
expect 2 "--out" campaign merge --out $work/no_campaign
for opt in --jobs --sample --sample-folders; do number campaign $opt "nan -1 1.5" run --campaign $C --out $o/c; done
number campaign --timeout-s "nan inf -1 0" run --campaign $C --out $o/c
expect 2 "--shard" campaign run --campaign $C --out $o/c --shard 3/2
# line_emulator
usage line_emulator --line baud=9600 --stats $o/l.json --udp 1:2:3:4; missing line_emulator --line
expect 2 "baud" line_emulator --line baud=nan --stats $o/l.json --udp 40001:40002:40003:40004
expect 2 "ber" line_emulator --line ber=-1 --stats $o/l.json --udp 40001:40002:40003:40004
expect 2 "--udp" line_emulator --line baud=9600 --stats $o/l.json --udp 1:2:3
expect 2 "--stats" line_emulator --line baud=9600 --stats $NOWRITE/l.json --udp 40001:40002:40003:40004
# scripts
S=scripts/svf
missing $S --mission; expect 2 "--bogus" $S --bogus; expect 2 "surplus_argument" $S surplus_argument
expect 0 "" $S --help
expect 2 "--port" $S --mission $M --no-build --port abc --out $o/svf
expect 2 "--port" $S --mission $M --no-build --port 70000 --out $o/svf
expect 2 "--mode" $S --mission $M --no-build --mode fast --out $o/svf
expect 2 "baud" $S --mission $M --no-build --no-plot --line baud=nan --out $o/svf
expect 2 "--out" $S --mission $M --no-build --no-plot --out $NOWRITE/svf
# scripts/mutate: usage errors before anything is built
expect 0 "--only" scripts/mutate --help; expect 0 "mutate " scripts/mutate --version
expect 2 "--bogus" scripts/mutate --bogus
expect 2 "--min-kill-rate" scripts/mutate --min-kill-rate 1.5
expect 2 "--jobs" scripts/mutate --jobs 0
missing scripts/mutate --list
expect 2 "no such file" scripts/mutate --list $o/no_such_list.txt
printf 'id: a\nfile: x\n' > $o/bad_mutants.txt
expect 2 "no 'find:' line" scripts/mutate --list $o/bad_mutants.txt
printf 'id: a\nfile: x\nfind: y\nreplace: z\ntests: t\nwhy: w\n\nid: a\n' > $o/dup_mutants.txt
expect 2 "used twice" scripts/mutate --list $o/dup_mutants.txt
expect 2 "no mutant 'nope'" scripts/mutate --only nope
# campaign-slurm with no Slurm configured and no local one up: exit 2 and how to get one.
if [ ! -f /etc/slurm/slurm.conf ]; then
  SLURM_CONF= FSVF_SLURM_DIR=$work/no_slurm expect 2 "scripts/slurm-local up" scripts/campaign-slurm --campaign $C --out $o/p --shards 1
fi
for s in campaign-parallel campaign-slurm; do
  expect 2 "--no-such-flag" scripts/$s --no-such-flag
  missing scripts/$s --campaign
  expect 2 "--shards" scripts/$s --campaign $C --out $o/p --shards nan
done

# A UDP port in use: found at once (exit 2), never a handshake wait.
busy=$((30000 + RANDOM % 20000))
socat -u UDP-RECV:$busy,bind=127.0.0.1 /dev/null & busy_pid=$!
sleep 0.3
expect 2 "Address already in use" line_emulator --line baud=9600 --stats $o/l.json --udp $((busy - 1)):$busy:$((busy + 1)):$((busy + 2))
expect 2 "in use" $S --mission $M --no-build --no-plot --port $((busy - 1)) --out $o/svf_busy
kill $busy_pid 2>/dev/null; wait $busy_pid 2>/dev/null

# The --help/--version contract of every script and test tool: exit 0, usage on stdout, the version
# line "NAME VERSION (REVISION)", and nothing else done (scripts/test --help neither configures nor
# builds: it must return at once).
contract() {  # NAME COMMAND...
  local name=$1; shift
  local log=$work/contract_$((++n)).txt rc=0 t0 t1
  t0=$(date +%s%N)
  FSVF_BIN_DIR=$bin timeout 20 "$@" --help > "$log" 2> "$log.err" < /dev/null || rc=$?
  t1=$(date +%s%N)
  if [ $rc -ne 0 ] || [ ! -s "$log" ] || [ $(( (t1 - t0) / 1000000 )) -gt 3000 ]; then
    fails=$((fails + 1)); echo "FAIL $name --help: exit $rc, $(wc -c < "$log") bytes on stdout, $(( (t1 - t0) / 1000000 )) ms"
  else passes=$((passes + 1)); fi
  rc=0
  FSVF_BIN_DIR=$bin timeout 20 "$@" --version > "$log" 2>&1 < /dev/null || rc=$?
  if [ $rc -ne 0 ] || ! grep -Eq "^$name [0-9.]+ \(" "$log"; then
    fails=$((fails + 1)); echo "FAIL $name --version: exit $rc: $(head -c 160 "$log")"
  else passes=$((passes + 1)); fi
}
for s in scripts/*; do
  [ -f "$s" ] && [ -x "$s" ] || continue
  case "$s" in *.py) continue ;; esac
  contract "$(basename "$s")" "$s"
done
for s in scripts/*.py; do
  case "$(basename "$s")" in run_plot_common.py|fsvf_version.py) continue ;; esac  # modules, not commands
  contract "$(basename "$s")" /usr/bin/python3 "$s"
done
for t in udp_spoof link_mitm catch_entries_check; do contract $t "$bin/$t"; done
# Options show their defaults in --help (CLI11: fsvf::ShowDefaults).
expect 0 "--peer-timeout-s FLOAT=2" vehicle_sim --help
expect 0 "--jobs INT:INT in [1 - 256]=2" campaign run --help

# Coverage: every executable of the build has cases.
while IFS=$'\t' read -r kind name _; do
  [ "$kind" = executable ] || continue
  [ -n "${covered[$name]:-}" ] || { echo "FAIL no exit-code cases for $name (add them to tests/cli/exit_codes.sh)"; fails=$((fails + 1)); }
done < "$build/modules.tsv"
echo "exit-code contract: $passes cases pass, $fails fail (${#KNOWN_BREAKS[@]} known breaks listed)"
[ $fails -eq 0 ]
