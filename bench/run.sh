#!/usr/bin/env bash
# granlift vs LIGGGHTS 3.8 and LAMMPS on the same steady shearing state, side by side.
#
#   bash bench/run.sh [--cases "1 3"] [--workers "1 2"] [--steps 2000] [--warmup 2000]
#                     [--repeats 3] [--from R=RUNDIR ...] [--liggghts-skin METRES]
#                     [--rounds K] [--core N] [--no-machine-check]
#
# For each case (size ratio R of examples/paper-base.toml): granlift builds the
# cell, runs `--warmup` pressure-controlled steps, freezes the walls, writes
# that exact state for LIGGGHTS and LAMMPS (bench/out/R<R>/liggghts/
# {data.lmp,in.shear,in.lammps}: same particles, sizes, Hertz/Mindlin contact
# model and material, time step, skin, controller) and times `--repeats` x
# `--steps` steps on 1 thread; then LIGGGHTS, then LAMMPS run the same steps
# on 1 MPI rank; then all three again on 2 workers (`--workers` says which
# counts; it must hold 1, whose run writes the state).
# `--from R=RUNDIR` starts case R instead from the last checkpoint of
# `granlift run ... --out RUNDIR` (a developed shearing state, e.g. after the
# paper's 2 s + 2 s; no warm-up): every run then starts from that one state.
# The 1-worker runs of all codes are pinned to the same core (`--core N`,
# default the last one allowed); on 2 workers each code binds one worker per
# core. Neighbour skin 0.1 d for LIGGGHTS and LAMMPS unless --liggghts-skin;
# granlift uses its own (0.1 d for its cell search, 0.012 d for its contact
# list). granlift runs the widest kernel the CPU supports, or the one
# GRANLIFT_KERNEL names (generic, avx2, avx512: `GRANLIFT_KERNEL=avx2` times
# an AVX2 CPU's kernel on an AVX-512 one).
# Prints a table and one JSON object per measurement
# (bench/out/results.jsonl). `--rounds K` repeats the whole sequence K times
# and reports each round's ratios and their median: on a shared machine
# whose speed drifts by 10-20 % over minutes, a ratio of two runs taken back
# to back is the robust figure, not either rate alone.
# Each round ends with a machine check (unless --no-machine-check): granlift
# on 1 thread alone on the other core, then two 1-thread processes at once,
# one per core. Their summed rate over the 1-thread rate on `--core` is
# what a second core can add to independent work at that moment: the
# ceiling for any 2-worker scaling (a slower or busy second core lowers it).
set -euo pipefail
cd "$(dirname "$0")/.."
cases="1 3"; workers="1 2"; kernels=""; steps=2000; warmup=2000; repeats=3; lskin=(); rounds=1; machine_check=1
core=$(taskset -pc $$ | sed 's/.*: *//; s/.*[,-]//')  # the last core this shell may use
declare -A from=()
while [ $# -gt 0 ]; do
  case "$1" in
    --cases) cases="$2"; shift 2;;
    --workers) workers="$2"; shift 2;;
    --kernels) kernels="$2"; shift 2;;
    --steps) steps="$2"; shift 2;;
    --warmup) warmup="$2"; shift 2;;
    --repeats) repeats="$2"; shift 2;;
    --rounds) rounds="$2"; shift 2;;
    --core) core="$2"; shift 2;;
    --no-machine-check) machine_check=0; shift;;
    --liggghts-skin) lskin=(--liggghts-skin "$2"); shift 2;;
    --from) [[ "$2" == *=* ]] || { echo "bench/run.sh: --from wants R=RUNDIR, got '$2'" >&2; exit 2; }
            from["${2%%=*}"]="${2#*=}"; shift 2;;
    *) echo "bench/run.sh: unknown option $1 (allowed: --cases, --workers, --kernels, --steps, --warmup, --repeats, --from, --liggghts-skin, --rounds, --core, --no-machine-check)" >&2; exit 2;;
  esac
done
[[ " $workers " == *" 1 "* ]] || { echo "bench/run.sh: --workers must include 1 (its run writes the state), got '$workers'" >&2; exit 2; }
{ command -v liggghts && command -v lmp; } >/dev/null || { SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo;
  $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq liggghts lammps time; }
[ -x /usr/bin/time ] || { SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo; DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq time; }
[ -x build/granlift ] || bash scripts/setup.sh
# The other core of the machine check: the first allowed one that is not $core.
other=$(taskset -pc $$ | sed 's/.*: *//' | python3 -c "
import sys
cores = []
for part in sys.stdin.read().strip().split(','):
    a, _, b = part.partition('-')
    cores += range(int(a), int(b or a) + 1)
print(next((c for c in cores if c != $core), ''))")
out=bench/out; mkdir -p "$out"; : > "$out/results.jsonl"
# libgomp's default wait policy (spin, then sleep), as a user gets it; on a
# machine shared with other jobs export OMP_WAIT_POLICY=passive first.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
peak_kb() { awk -F: '/Maximum resident set size/ {gsub(/ /,"",$2); print $2}' "$1"; }
for R in $cases; do
 for round in $(seq "$rounds"); do
  dir="$out/R$R"; [ "$rounds" -gt 1 ] && dir="$out/R$R/round$round"; mkdir -p "$dir"
  if [ -n "${from[$R]:-}" ]; then
    start=("${from[$R]}/case.resolved.toml" --from "${from[$R]}")
  else
    start=(examples/paper-base.toml --set intruder.size_ratio=$R --warmup "$warmup")
  fi
  # Per worker count, granlift then LIGGGHTS back to back (the ratios
  # compare these pairs). One core: both codes pinned to the same core,
  # $core (left alone, Open MPI binds its one rank to core 0 and granlift's
  # thread floats, and the cores of a VM can differ in speed). Two: each
  # code's workers bound one per core (Open MPI's default for its ranks;
  # OMP_PROC_BIND=true for granlift's threads).
  for w in $workers; do
    if [ "$w" -eq 1 ]; then
      pin=(taskset -c "$core"); gomp=(OMP_NUM_THREADS=1); mpi=(--bind-to none)
      ldir=(--liggghts-dir "$dir/liggghts" "${lskin[@]}")
    else
      pin=(); gomp=(OMP_NUM_THREADS=2 OMP_PROC_BIND=true); mpi=(); ldir=()
    fi
    # One granlift run per kernel in --kernels (default: the binary's own
    # choice); the first writes the state for LIGGGHTS and LAMMPS.
    first=1
    for k in ${kernels:-default}; do
      kenv=(); suffix=""
      [ "$k" != default ] && kenv=(GRANLIFT_KERNEL="$k")
      [ "$first" -eq 0 ] && { suffix="-$k"; ldir_k=(); } || ldir_k=("${ldir[@]}")
      env "${gomp[@]}" "${kenv[@]}" "${pin[@]}" /usr/bin/time -v -o "$dir/time-granlift-$w$suffix.txt" ./build/granlift bench \
        "${start[@]}" --steps "$steps" --repeats "$repeats" --threads "$w" "${ldir_k[@]}" > "$dir/granlift-$w$suffix.jsonl"
      python3 - "$dir/granlift-$w$suffix.jsonl" "$(peak_kb "$dir/time-granlift-$w$suffix.txt")" "$R" "$round" "$core" >> "$out/results.jsonl" <<'PY'
import json, sys
for line in open(sys.argv[1]):
    j = json.loads(line)
    j["peak_memory_kb"] = int(sys.argv[2])
    j["size_ratio"] = float(sys.argv[3])
    j["round"] = int(sys.argv[4])
    j["pinned_to_core"] = int(sys.argv[5]) if j["threads"] == 1 else None
    print(json.dumps(j))
PY
      first=0
    done
    np=$w
    # LIGGGHTS, then LAMMPS, on the same state (in.shear, in.lammps; one data.lmp).
    for code in liggghts lammps; do
      if [ "$code" = liggghts ]; then exe=liggghts; input=in.shear; tag=$np
      else exe=lmp; input=in.lammps; tag=lammps-$np; fi
      (cd "$dir/liggghts" && "${pin[@]}" /usr/bin/time -v -o "../time-$code-$np.txt" \
         mpirun --oversubscribe "${mpi[@]}" -np "$np" $exe -in $input -log "log-$tag.lammps" > "stdout-$tag.txt" 2>&1)
      cpu=$(awk -F: '/User time|System time/ {s += $2} END {print s}' "$dir/time-$code-$np.txt")
      python3 - "$dir/liggghts/log-$tag.lammps" "$(peak_kb "$dir/time-$code-$np.txt")" "$R" "$np" "$steps" "$cpu" "$round" "$core" "$code" "$input" >> "$out/results.jsonl" <<'PY'
import json, re, statistics, sys
log, peak, R, np_, steps = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
rnd = int(sys.argv[7])
core = int(sys.argv[8]) if np_ == 1 else None
code, script = sys.argv[9], sys.argv[10]
cpu = float(sys.argv[6])  # whole process, all ranks: setup + every timed run
text = open(log).read()
loops = [(float(m.group(1)), int(m.group(3)), int(m.group(4))) for m in
         re.finditer(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)]
timed = [l for l in loops if l[1] == steps]
rates = [l[1] * l[2] / l[0] for l in timed]
builds = [int(b) for b in re.findall(r"Neighbor list builds = (\d+)", text)]
inp = open(log.rsplit("/", 1)[0] + "/" + script).read()
skin = float(re.search(r"^neighbor ([0-9.eE+-]+) bin", inp, re.M).group(1))
version = "3.8.0 (Debian)" if code == "liggghts" else re.search(r"LAMMPS \(([^)]*)\)", text).group(1) + " (Debian)"
contact = re.search(r"^pair_coeff \* \* (.*)$", inp, re.M)
print(json.dumps({"code": code, "version": version, "mpi_ranks": np_, "size_ratio": R, "round": rnd, "pinned_to_core": core,
                  "contact_model": contact.group(1) if contact and contact.group(1) else "hertz tangential history",
                  "particles": timed[0][2], "steps": steps, "repeats": len(timed),
                  "particle_steps_per_second": statistics.median(rates), "rates": rates,
                  "wall_seconds_median": statistics.median([l[0] for l in timed]),
                  "peak_memory_kb": peak * np_, "skin": skin,
                  "neighbor_builds_per_run": builds[-len(timed):] if builds else None,
                  # upper bound on CPU per step (includes read_data and setup)
                  "particle_steps_per_cpu_second": timed[0][2] * steps * len(timed) / cpu}))
PY
    done
  done
  if [ "$machine_check" -eq 1 ] && [ -n "$other" ]; then
    g1=(./build/granlift bench "${start[@]}" --steps "$steps" --repeats "$repeats" --threads 1)
    OMP_NUM_THREADS=1 taskset -c "$other" "${g1[@]}" > "$dir/machine-alone-$other.jsonl"
    OMP_NUM_THREADS=1 taskset -c "$other" "${g1[@]}" > "$dir/machine-pair-$other.jsonl" &
    pair=$!
    OMP_NUM_THREADS=1 taskset -c "$core" "${g1[@]}" > "$dir/machine-pair-$core.jsonl"
    wait "$pair"
    python3 - "$dir" "$core" "$other" "$R" "$round" >> "$out/results.jsonl" <<'PY'
import json, sys
d, core, other, R, rnd = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5])
rate = lambda f: json.loads(open(f).read().splitlines()[-1])["particle_steps_per_second"]
alone = {core: rate(f"{d}/granlift-1.jsonl"), other: rate(f"{d}/machine-alone-{other}.jsonl")}
pair = {c: rate(f"{d}/machine-pair-{c}.jsonl") for c in (core, other)}
print(json.dumps({"code": "machine", "what": "granlift 1-thread processes: alone on each core, then two at once (one per core)",
                  "size_ratio": R, "round": rnd, "core": core, "other_core": other,
                  "alone_particle_steps_per_second": {str(c): v for c, v in alone.items()},
                  "together_particle_steps_per_second": {str(c): v for c, v in pair.items()},
                  "together_over_alone_on_core": sum(pair.values()) / alone[core]}))
PY
  fi
 done
done
python3 - "$out/results.jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
machine = [r for r in rows if r["code"] == "machine"]
rows = [r for r in rows if r["code"] != "machine"]
# granlift rows of several kernels (--kernels) are told apart by their kernel.
kernels = sorted({r.get("kernel") for r in rows if r["code"] == "granlift"} - {None})
print(f"{'code':16s} {'R':>3s} {'round':>5s} {'workers':>7s} {'particles':>9s} {'steps':>6s} {'wall s':>8s} {'p-steps/s':>10s} {'p-steps/cpu-s':>13s} {'MB':>7s} {'B/particle':>10s}")
for r in rows:
    w = r.get("threads", r.get("mpi_ranks"))
    code = r["code"] + (f"/{r['kernel']}" if r["code"] == "granlift" and len(kernels) > 1 else "")
    print(f"{code:16s} {r['size_ratio']:3.0f} {r.get('round', 1):5d} {w:7d} {r['particles']:9d} {r['steps']:6d} {r['wall_seconds_median']:8.2f} "
          f"{r['particle_steps_per_second']:10.3g} {r.get('particle_steps_per_cpu_second', 0):13.3g} {r['peak_memory_kb']/1024:7.1f} {r['peak_memory_kb']*1024/r['particles']:10.0f}")
import statistics
for r in rows:
    if r["code"] == "granlift" and len(kernels) > 1:
        r["code"] = f"granlift/{r['kernel']}"
labels = sorted({r["code"] for r in rows if r["code"].startswith("granlift")})
by = {(r["code"], r["size_ratio"], r.get("threads", r.get("mpi_ranks")), r.get("round", 1)): r for r in rows}
for R in sorted({r["size_ratio"] for r in rows}):
    rounds = sorted({r.get("round", 1) for r in rows if r["size_ratio"] == R})
    med = {}
    for k in rounds:
        tag = f"R={R:.0f}" + (f", round {k}" if len(rounds) > 1 else "")
        for w in (1, 2):
            for gl in labels:
                for other, name in (("liggghts", "LIGGGHTS"), ("lammps", "LAMMPS")):
                    g, l = by.get((gl, R, w, k)), by.get((other, R, w, k))
                    if g and l:
                        rw = g['particle_steps_per_second'] / l['particle_steps_per_second']
                        rc = g['particle_steps_per_cpu_second'] / l['particle_steps_per_cpu_second']
                        med.setdefault(("wall", w, f"{gl} / {name}"), []).append(rw)
                        print(f"{tag}, {w} core(s): {gl} / {name} = {rw:.2f} (wall), {rc:.2f} (CPU time)")
        g1, g2 = by.get((labels[0], R, 1, k)), by.get((labels[0], R, 2, k))
        if g1 and g2:
            s21 = g2['particle_steps_per_second'] / g1['particle_steps_per_second']
            med.setdefault(("scale", 2, ""), []).append(s21)
            print(f"{tag}: granlift 2-thread / 1-thread = {s21:.2f}")
        for m in machine:
            if m["size_ratio"] == R and m["round"] == k:
                a, t = m["alone_particle_steps_per_second"], m["together_particle_steps_per_second"]
                c, o = str(m["core"]), str(m["other_core"])
                print(f"{tag}: machine check: granlift 1 thread alone {a[c]:.3g} on core {c}, {a[o]:.3g} on core {o}; "
                      f"two at once {t[c]:.3g} + {t[o]:.3g} = {m['together_over_alone_on_core']:.2f}x the first "
                      f"(the ceiling of 2 / 1 workers now)")
    if len(rounds) > 1:
        for (kind, w, name), v in sorted(med.items()):
            what = f"{name}, {w} core(s)" if kind == "wall" else "granlift 2-thread / 1-thread"
            print(f"R={R:.0f}, median of {len(v)} rounds: {what} = {statistics.median(v):.2f} "
                  f"(range {min(v):.2f}-{max(v):.2f})")
PY
