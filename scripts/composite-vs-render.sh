#!/usr/bin/env bash
# The harbour time-lapse two ways, timed in one run so both see the same machine: tracing the
# 48 frames with their EXR layers, then compositing 48 frames from those layers (no ray
# traced). The claim in examples/README.md ("about 10 times less" CPU for the composite) is
# what this prints.
#
#   cargo build --release && scripts/composite-vs-render.sh
#
# Knobs: SHADETREE (target/release/shadetree), ROUNDS (2). Writes only under target/.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${SHADETREE:-target/release/shadetree}"
[ -x "$BIN" ] || { echo "no $BIN: cargo build --release first" >&2; exit 2; }
OUT="target/composite-vs-render"
mkdir -p "$OUT"
L="$OUT/layers_####.exr"
for round in $(seq "${ROUNDS:-2}"); do
    /usr/bin/time -f "round $round render:    %e s wall, %U s CPU" \
        "$BIN" render examples/harbour/harbour.toml --exr "$L" -o "$OUT/frame_####.png" --quiet
    /usr/bin/time -f "round $round composite: %e s wall, %U s CPU" \
        "$BIN" composite examples/harbour/retime.shade --layer T00="$L:T00" --layer T01="$L:T01" \
        --layer T10="$L:T10" --layer T11="$L:T11" --layer S="$L:sunlight" --frames 0..47 \
        --fps 23.5 -o "$OUT/retimed_####.png" --quiet
done
