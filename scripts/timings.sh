#!/usr/bin/env bash
# The per-command times quoted in examples/README.md, re-measured: each timed command of that
# page run with the release binary, printing wall and CPU (user + sys) seconds per round and
# the load at the start of each (the page's numbers are from a 2-core machine; on a loaded
# machine wall time says little, CPU time more). Outputs go under target/timings/, except
# examples/synthesis/run.sh, which builds (a no-op after the build) and writes its own
# examples/synthesis/out/, as the page says.
#
#   cargo build --release && scripts/timings.sh
#
# Knobs: SHADETREE (target/release/shadetree), ROUNDS (1), ONLY (a substring of the labels).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${SHADETREE:-target/release/shadetree}"
[ -x "$BIN" ] || { echo "no $BIN: cargo build --release first" >&2; exit 2; }
OUT="target/timings"
mkdir -p "$OUT/frames"

FAILED=0
# t LABEL COMMAND...: one timed run, unless ONLY is set and LABEL does not contain it.
t() {
    local label="$1"
    shift
    [[ -z "${ONLY:-}" || "$label" == *"$ONLY"* ]] || return 0
    local load
    load="$(cut -d' ' -f1 /proc/loadavg)"
    /usr/bin/time -f "%e %U %S" -o "$OUT/time" "$@" > "$OUT/log" 2>&1 ||
        { echo "$label: failed (see $OUT/log)" >&2; FAILED=1; return 0; }
    read -r wall user sys < "$OUT/time"
    awk -v l="$label" -v w="$wall" -v u="$user" -v s="$sys" -v load="$load" \
        'BEGIN { printf "%-28s %6.2f s wall %6.2f s CPU  (load %s)\n", l, w, u + s, load }'
}

for round in $(seq "${ROUNDS:-1}"); do
    echo "round $round"
    # Still life (640x480)
    t "still-life charcoal" "$BIN" render examples/still-life/charcoal.toml -o "$OUT/charcoal.png" --quiet
    t "still-life crosshatch" "$BIN" render examples/still-life/crosshatch.toml -o "$OUT/crosshatch.png" --quiet
    # Lines
    t "lines still-life (+svg)" "$BIN" render examples/lines/still-life.toml -o "$OUT/ink.png" --svg "$OUT/ink.svg" --quiet
    t "lines mirror" "$BIN" render examples/lines/mirror.toml -o "$OUT/mirror.png" --quiet
    # Mapping: 24 frames at 240x180 each, then a GIF
    t "mapping camera (24 frames)" "$BIN" render examples/mapping/camera.toml --frames 1..24 -o "$OUT/frames/camera_####.png" --quiet
    t "mapping camera gif" "$BIN" gif "$OUT"/frames/camera_*.png -o "$OUT/camera.gif" --fps 12
    t "mapping triplanar (24 frames)" "$BIN" render examples/mapping/triplanar.toml --frames 1..24 -o "$OUT/frames/triplanar_####.png" --quiet
    # Texture synthesis: every step, then the still life in the synthesized tones
    t "synthesis run.sh" sh examples/synthesis/run.sh
    t "synthesis render" "$BIN" render examples/synthesis/render.toml -o "$OUT/synth.png" --quiet
done
exit "$FAILED"
