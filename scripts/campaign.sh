#!/usr/bin/env bash
# The paper-phase campaign (examples/paper-campaign.toml, docs/validation.md)
# across machines and sessions. Its runs live in runs/campaign (ignored);
# the record of each finished case (summary.json, case.toml, provenance.json:
# what the gather and the report read) and the fluid solution's tables
# (fluid/: forces per slip, surface maps) are kept in validation/campaign/, so
# that a fresh checkout continues where the last one stopped.
#
#   bash scripts/campaign.sh restore   # validation/campaign -> runs/campaign (finished cases are skipped)
#   bash scripts/campaign.sh run       # restore, then the sweep in the background (nice, 2 jobs)
#   bash scripts/campaign.sh fluid     # the fluid analogue of the base case (Sec. 3.3) into runs/campaign/fluid
#   bash scripts/campaign.sh save      # runs/campaign -> validation/campaign (finished cases only)
#   bash scripts/campaign.sh report    # gather, report.html, and docs/validation.md
#
# GRANLIFT (default build/granlift) is the binary; `run` copies it to
# runs/bin/granlift-campaign so that a rebuild does not change the binary
# under running cases. CAMPAIGN_GROUPS orders the groups (cases a claim needs first).
set -euo pipefail
cd "$(dirname "$0")/.."
study=examples/paper-campaign.toml
out=runs/campaign
keep=validation/campaign
exe="${GRANLIFT:-build/granlift}"
groups="${CAMPAIGN_GROUPS:-fig12a-imposed,fig2,fig12a-free,fig3,figA1,fig4a,fig4b,fig4c,fig4c-r2,fig12a-imposed-r3}"
files=(summary.json case.toml provenance.json)

copy_finished() {  # from to: every case of `from` with a summary.json that `to` lacks
  local from="$1" to="$2" n=0
  [ -d "$from/cases" ] || { echo "0"; return; }
  for d in "$from"/cases/*/; do
    local name
    name="$(basename "$d")"
    [ -f "$d/summary.json" ] || continue
    [ -f "$to/cases/$name/summary.json" ] && cmp -s "$d/summary.json" "$to/cases/$name/summary.json" && continue
    mkdir -p "$to/cases/$name"
    for f in "${files[@]}"; do [ -f "$d/$f" ] && cp "$d/$f" "$to/cases/$name/$f"; done
    n=$((n + 1))
  done
  echo "$n"
}

# The fluid solution's tables (the flow-field and pathline tables, ~1 MB a
# slip, are made again by `fluid`).
copy_fluid() {  # from to
  [ -f "$1/fluid/fluid.csv" ] || return 0
  mkdir -p "$2/fluid"
  cp "$1"/fluid/fluid.csv "$1"/fluid/fluid.units.json "$2/fluid/"
  cp "$1"/fluid/fluid_surface_*.csv "$1"/fluid/fluid_surface_*.units.json "$2/fluid/" 2>/dev/null || true
}

case "${1:-}" in
  restore)
    echo "campaign: restored $(copy_finished "$keep" "$out") finished cases from $keep into $out"
    [ -f "$out/fluid/fluid.csv" ] || copy_fluid "$keep" "$out"
    ;;
  save)
    # Summaries of earlier builds get the current wall-pressure check first.
    "$exe" sweep "$study" --out "$out" --gather-only --refresh-checks
    echo "campaign: saved $(copy_finished "$out" "$keep") finished cases from $out into $keep"
    copy_fluid "$out" "$keep"
    ;;
  fluid)
    # The paper's CFD (Sec. 3.3, Figs. 2, 6, 9-14) is of the base case, R = 3.
    OMP_NUM_THREADS=1 nice -n 5 "$exe" fluid examples/paper-base.toml \
      --slip "${FLUID_SLIPS:-0,0.05,0.1,0.2,0.3,0.5}" --out "$out/fluid"
    ;;
  run)
    "$0" restore
    mkdir -p runs/bin
    cp "$exe" runs/bin/granlift-campaign
    git rev-parse HEAD > runs/bin/granlift-campaign.commit
    OMP_WAIT_POLICY=passive nohup nice -n 19 runs/bin/granlift-campaign sweep "$study" --out "$out" \
      --jobs "${JOBS:-2}" --groups "$groups" >> runs/campaign.log 2>&1 &
    echo "campaign: sweep started (pid $!); progress in runs/campaign.log and $out/cases/*/log.txt"
    ;;
  report)
    "$exe" sweep "$study" --out "$out" --gather-only --refresh-checks
    md="$(mktemp)"
    trap 'rm -f "$md"' EXIT
    "$exe" report "$out" --out "$out/report.html" --markdown "$md" --no-figures
    done_cases=$(ls "$out"/cases/*/summary.json 2>/dev/null | wc -l)
    total=$("$exe" sweep "$study" --dry-run | sed -n 's/^# \([0-9]*\) cases from.*/\1/p')
    {
      cat <<EOF
# Validation: the paper's claims against granlift

This page is generated, not written: it is \`granlift report\` (docs/report.md)
on the campaign at the paper's phases (\`examples/paper-campaign.toml\`,
$total cases, 2 + 2 + 4 s), judged by \`examples/paper-claims.toml\`, made by
\`bash scripts/campaign.sh report\`. The finished cases' records are in
\`validation/campaign/\`; \`bash scripts/campaign.sh run\` continues the
campaign (docs/studies.md).

State of this version: commit $(git rev-parse --short HEAD), $done_cases of
the $total cases finished (one thread each); every claim that needs an
unfinished case is *not run*, with the value from the finished ones marked
*partial*. The contact law and the engine are checked in docs/engine.md, the
fluid solver in docs/fluid.md, the wall-pressure selection in
docs/shear-cell.md.

EOF
      sed 1d "$md"
    } > docs/validation.md
    echo "campaign: wrote docs/validation.md ($done_cases of $total cases) and $out/report.html"
    ;;
  *)
    sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
    ;;
esac
