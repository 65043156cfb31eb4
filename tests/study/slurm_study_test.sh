#!/usr/bin/env bash
# A study run on a real one-node Slurm (scripts/slurm-one-node.sh) through
# `granlift sweep --prepare`, `sbatch` and `granlift sweep --gather-only`:
#   bash tests/study/slurm_study_test.sh GRANLIFT submit
#       4 tiny cases: sbatch --wait, gather, results.csv holds 4 finished rows
#   bash tests/study/slurm_study_test.sh GRANLIFT resubmit
#       scancel the array once two cases have finished and another has a
#       checkpoint, submit it again: the finished cases are skipped (their
#       summaries untouched), the cut ones resume and equal an uninterrupted
#       run, all 4 finish
# Opt-in, GRANLIFT_SLURM_TEST=1: it needs root, slurm-wlm and munge, and
# starts daemons (stopped at the end however the test ends). Exit 77 (ctest:
# skipped) without it. About 30-60 s on 2 busy cores.
set -euo pipefail

granlift=${1:?usage: slurm_study_test.sh GRANLIFT submit|resubmit}
mode=${2:?usage: slurm_study_test.sh GRANLIFT submit|resubmit}
if [ "${GRANLIFT_SLURM_TEST:-0}" != 1 ]; then
  echo "skipped: set GRANLIFT_SLURM_TEST=1 to run it (needs root, slurm-wlm and munge; starts daemons)"
  exit 77
fi
granlift=$(cd "$(dirname "$granlift")" && pwd)/$(basename "$granlift")
root=$(cd "$(dirname "$0")/../.." && pwd)
node=$root/scripts/slurm-one-node.sh
work=$(mktemp -d /tmp/granlift-slurm-test-XXXXXX)
chmod 755 "$work"
passed=0
cleanup() {
  bash "$node" stop "$work/slurm" || true
  say "daemons stopped"
  if [ "$passed" = 1 ]; then rm -rf "$work"; else echo "kept for inspection: $work"; fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM
fail() { echo "FAIL: $*" >&2; exit 1; }
t0=$SECONDS
say() { printf '[%3d s] %s\n' $((SECONDS - t0)) "$*"; }

conf=$(bash "$node" start "$work/slurm" $$) || fail "the one-node Slurm did not start"
eval "$conf"
say "one-node Slurm up: $(sinfo -h -o '%P %D node %c CPUs %T')"

# Four R = 1 cells of about 310 particles (4 x 4 x 16 d_i), 32,000 steps
# each (about 1-3 s), a checkpoint every 2,000 steps.
cat > "$work/study.toml" <<'EOF'
title = "slurm test: four tiny cells"
[base]
intruder.size_ratio = 1
domain.length = 4
domain.width = 4
domain.height = 16
controller.exclusion_radius = 1
run.pressure_time = 0.1
run.settle_time = 0.02
run.measure_time = 0.2
output.checkpoint_interval = 0.02
[[axis]]
key = "flow.slip_velocity_scaled"
values = [0, 1, 2, 3]
EOF
out=$work/study
prep=$("$granlift" sweep "$work/study.toml" --prepare "$out" --threads 1 2>&1) || fail "prepare: $prep"
echo "$prep"
grep -q "4 to start" <<<"$prep" || fail "prepare did not count 4 cases to start"
grep -qx '#SBATCH --array=0-3' "$out/sweep.sbatch" || fail "sweep.sbatch has no 4-task array"
[ "$(wc -l < "$out/cases.txt")" = 4 ] || fail "cases.txt does not list 4 cases"
mapfile -t names < "$out/cases.txt"

done_count() { local n=0 c; for c in "${names[@]}"; do [ -e "$out/cases/$c/summary.json" ] && n=$((n + 1)); done; echo $n; }
cut_count() {  # checkpointed, not finished
  local n=0 c
  for c in "${names[@]}"; do
    [ -e "$out/cases/$c/checkpoint.bin" ] && [ ! -e "$out/cases/$c/summary.json" ] && n=$((n + 1))
  done
  echo $n
}
wait_gone() {  # wait_gone JOBID: until squeue no longer lists it
  for _ in $(seq 600); do [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return 0; sleep 0.1; done
  fail "job $1 still in squeue after 60 s"
}
gather() {
  local g
  g=$("$granlift" sweep "$work/study.toml" --out "$out" --gather-only 2>&1) || fail "gather: $g"
  echo "$g"
  grep -q "results.csv: 4 rows, 4 with results" <<<"$g" || fail "gather did not find 4 finished cases"
}
# results.csv: header first, 4 rows, all done, the 4 slips, finite lift and
# drag, performance.resumed true exactly for the cases named as arguments.
check_results() {
  /usr/bin/python3 - "$out/results.csv" "$@" <<'EOF'
import csv, math, sys
resumed = set(sys.argv[2:])
with open(sys.argv[1]) as f:
    head = f.readline()
    assert head.startswith("name,status,groups,"), "results.csv header: " + head[:60]
    f.seek(0)
    rows = list(csv.DictReader(f))
assert len(rows) == 4, f"{len(rows)} rows"
for r in rows:
    assert r["status"] == "done" and r["groups"] == "main", (r["name"], r["status"], r["groups"])
    for k in ("measure.lift.mean", "measure.drag.mean", "scaled.lift"):
        assert math.isfinite(float(r[k])), (r["name"], k, r[k])
    assert r["performance.resumed"] == ("true" if r["name"] in resumed else "false"), \
        (r["name"], "performance.resumed", r["performance.resumed"])
slips = sorted(float(r["case.flow.slip_velocity_scaled"]) for r in rows)
assert slips == [0, 1, 2, 3], slips
print("results.csv: 4 rows done; u*_s, F*_L, resumed:")
for r in sorted(rows, key=lambda r: float(r["case.flow.slip_velocity_scaled"])):
    print(f"  {float(r['case.flow.slip_velocity_scaled']):g}  {float(r['scaled.lift']):+.4f}  {r['performance.resumed']}")
EOF
}

case "$mode" in
submit)
  say "sbatch --wait $out/sweep.sbatch"
  job=$(timeout 300 sbatch --parsable --wait "$out/sweep.sbatch") || fail "sbatch --wait failed (job ${job:-?})"
  say "array $job finished"
  for i in 0 1 2 3; do
    f=$out/slurm/${job}_$i.out
    [ -f "$f" ] || fail "no task output $f"
    grep -q ": done$" "$f" || fail "task $i did not finish its case: $(cat "$f")"
    grep -q "(slurm job ${job}_$i)" "$out/cases/${names[$i]}/log.txt" || fail "task $i's log has no header of job ${job}_$i"
  done
  gather
  check_results  # none resumed
  ;;
resubmit)
  # Two tasks at a time whatever the node's CPUs: the cancel comes when the
  # first two cases have finished and one of the next two has its first
  # checkpoint, far from its end.
  job=$(sbatch --parsable --array=0-3%2 "$out/sweep.sbatch") || fail "sbatch failed"
  say "submitted array $job (--array=0-3%2); waiting until two cases have finished and another has a checkpoint"
  for _ in $(seq 1200); do
    [ "$(done_count)" -ge 2 ] && [ "$(cut_count)" -ge 1 ] && break
    sleep 0.1
  done
  scancel "$job"
  wait_gone "$job"
  n_done=$(done_count)
  n_cut=$(cut_count)
  say "scancel $job: $n_done finished, $n_cut cut with a checkpoint"
  [ "$n_done" -ge 1 ] && [ "$n_done" -lt 4 ] || fail "$n_done cases finished before the cancel (want 1-3)"
  [ "$n_cut" -ge 1 ] || fail "no case was cut with a checkpoint"
  declare -A sum_before was_cut
  cut=()
  for c in "${names[@]}"; do
    if [ -e "$out/cases/$c/summary.json" ]; then
      sum_before[$c]=$(sha256sum < "$out/cases/$c/summary.json")
    elif [ -e "$out/cases/$c/checkpoint.bin" ]; then
      cut+=("$c")
      was_cut[$c]=1
    fi
  done
  # The sweep's own status of each case agrees.
  status=$("$granlift" sweep "$work/study.toml" --out "$out" --dry-run)
  [ "$(grep -c ' done ' <<<"$status")" = "$n_done" ] || fail "dry-run status: $status"
  [ "$(grep -c ' incomplete ' <<<"$status")" = "$n_cut" ] || fail "dry-run status: $status"

  say "sbatch --wait $out/sweep.sbatch (again)"
  job2=$(timeout 300 sbatch --parsable --wait "$out/sweep.sbatch") || fail "second sbatch --wait failed"
  say "array $job2 finished"
  for i in 0 1 2 3; do
    c=${names[$i]}
    f=$out/slurm/${job2}_$i.out
    if [ -n "${sum_before[$c]:-}" ]; then
      grep -q "finished already" "$f" || fail "finished case $c was not skipped: $(cat "$f")"
      [ "$(sha256sum < "$out/cases/$c/summary.json")" = "${sum_before[$c]}" ] || fail "$c's summary.json changed"
    else
      grep -q ": done$" "$f" || fail "task $i did not finish $c: $(cat "$f")"
      if [ -n "${was_cut[$c]:-}" ]; then
        grep -q -- "--resume$" "$f" || fail "cut case $c was not resumed: $(cat "$f")"
      fi
    fi
  done
  gather
  check_results "${cut[@]}"
  # A resumed case equals the same case run without interruption.
  c=${cut[0]}
  say "reference: $c run without interruption"
  "$granlift" run "$out/cases/$c/case.toml" --out "$work/reference" --quiet > /dev/null 2>&1 || fail "reference run"
  /usr/bin/python3 - "$out/cases/$c/summary.json" "$work/reference/summary.json" <<'EOF' || fail "resumed $c differs from the uninterrupted run"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert a["performance"]["resumed"] is True, "not resumed"
assert a["measure"] == b["measure"], "measure differs"
print("resumed case's measure block equals the uninterrupted run's, bit for bit")
EOF
  cmp -s "$out/cases/$c/timeseries.csv" "$work/reference/timeseries.csv" || fail "timeseries.csv differs"
  ;;
*) fail "mode '$mode': submit or resubmit" ;;
esac
say "PASS ($mode)"
passed=1
