#!/usr/bin/env bash
# The sanitizer job: AddressSanitizer + UndefinedBehaviorSanitizer build (in
# build-asan/, apart from the Release build) of the core unit tests, the
# fault corpus and the granlift binary; runs them and a tiny case. Any
# finding aborts with a non-zero exit. Run after scripts/setup.sh (the
# packages). Most of its time is compiling the tree (without the fluid
# solver and the benchmarks) at -O1; the tests take a few minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc)"
# -O1 keeps the tests fast enough; no -march=native, fluid solver or
# benchmarks (not part of the job).
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Asan -DGRANLIFT_NATIVE=OFF -DGRANLIFT_FLUID=OFF \
  -DGRANLIFT_BENCH=OFF ${GRANLIFT_CMAKE_ARGS:-} \
  -DCMAKE_CXX_FLAGS="-O1 -g1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
targets=(granlift test_core test_contact test_neighbor test_integrate test_cell test_io test_cli)
cmake --build build-asan -j"$jobs" --target "${targets[@]}"
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export OMP_WAIT_POLICY=passive
# The core unit tests (labels are the src/ parts) and the fault corpus of
# the command line.
ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 900 \
  -L '^(core|contact|neighbor|integrate|cell|io)$'
ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 900 -L '^cli$' -R '^FaultCorpus'
# A tiny run end to end, then resumed from its checkpoint.
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
tiny=tests/data/tiny-fault-case.toml  # the fault corpus's tiny cell, here on 2 threads
build-asan/granlift run "$tiny" --set run.threads=2 --quiet --out "$out/run"
build-asan/granlift run "$tiny" --set run.threads=2 --quiet --resume --out "$out/run"
echo "sanitizer job: no findings"
