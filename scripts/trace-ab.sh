#!/usr/bin/env bash
# A/B of two builds of shadetree's tracer on the embree-compare harness's rays, alternating
# runs so both see the same machine noise (single runs drift 10-30 % on shared machines; this
# compares to ~3 %). Needs one `../shared/bench/embree-compare/run.sh` from the project root
# first (it makes target/embree-compare/: rays, venv, harness).
#
#   cp target/embree-compare/harness/target/release/embree-compare /tmp/A   # before a change
#   (change, then rebuild the harness:)
#   cargo build --release -q --manifest-path target/embree-compare/harness/Cargo.toml \
#       --target-dir target/embree-compare/harness/target
#   scripts/trace-ab.sh /tmp/A target/embree-compare/harness/target/release/embree-compare
#
# Knobs: ROUNDS (3) REPS (2) MESH (bunny) THREADS (1). Prints per ray class the median
# cpu_mrays of each binary, B/A, and every round's value.
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: scripts/trace-ab.sh BINARY_A BINARY_B" >&2; exit 2; }
W="target/embree-compare"
[ -d "$W/data/rays" ] || { echo "no $W/data: run ../shared/bench/embree-compare/run.sh first" >&2; exit 2; }
EMB="$(ls "$W"/venv/lib/python3*/site-packages/embreex.libs/libembree4* | head -1)"
for _ in $(seq "${ROUNDS:-3}"); do
  for side in A B; do
    bin="$1"; [ "$side" = B ] && bin="$2"
    echo "$side $(THREADS="${THREADS:-1}" "$bin" "$W/data" "${MESH:-bunny}" "$EMB" shadetree "${REPS:-2}")"
  done
done | python3 -c '
import json, statistics, sys
runs = {"A": {}, "B": {}}
for line in sys.stdin:
    side, record = line.split(" ", 1)
    for key, value in json.loads(record).items():
        if isinstance(value, dict):
            runs[side].setdefault(key, []).append(value["cpu_mrays"])
for key, a in runs["A"].items():
    b = runs["B"][key]
    ma, mb = statistics.median(a), statistics.median(b)
    rounds = lambda xs: " ".join("%.2f" % x for x in xs)
    print("%-11s A %.2f  B %.2f  B/A %.3f   A: %s  B: %s" % (key, ma, mb, mb / ma, rounds(a), rounds(b)))
'
