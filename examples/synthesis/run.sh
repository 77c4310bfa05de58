#!/bin/sh
# Texture synthesis (thesis ch. 5, Figures 5.2 and 5.3) with the shadetree CLI only.
# Run from the repository root:  sh examples/synthesis/run.sh
#
#  1. the input: one charcoal grain image made by `gen charcoal` (a light tone, mean ~0.79);
#  2. Figure 5.2: `synth` moves it to goal 58 and to goal 127 (of 255);
#  3. Figure 5.3: nine goals from the same input become a tone set (`tones --normalize
#     --tileable` equalises their mean steps and makes them seamless), rendered on the
#     still life by render.toml.
# Everything lands in examples/synthesis/out/ (not committed).
set -eu
cargo build --release -q
BIN=${CARGO_TARGET_DIR:-target}/release/shadetree
OUT=examples/synthesis/out
mkdir -p "$OUT/gen" "$OUT/synth" "$OUT/tones"

"$BIN" gen charcoal -o "$OUT/gen" --tones 9 --size 256 --seed 1 > /dev/null
cp "$OUT/gen/tone_7.png" "$OUT/input.png"

# Figure 5.2. Twelve passes of a 5x5 box bring the mean close to the goal; the command
# prints the mean after every pass (more passes overshoot, oscillate and harden the grain).
for goal in 58 127; do
    "$BIN" synth "$OUT/input.png" -o "$OUT/goal_$goal.png" --goal "$goal" --kernel 5 --iterations 12
done

# Figure 5.3: nine synthesized tones, dark to light (24 passes so the darkest goals are
# reached from this light input), equalised into a tone set.
i=0
for goal in 20 48 76 104 132 160 188 216 240; do
    "$BIN" synth "$OUT/input.png" -o "$OUT/synth/synth_$i.png" --goal "$goal" --kernel 5 --iterations 24 > /dev/null
    i=$((i + 1))
done
"$BIN" tones "$OUT"/synth/synth_*.png -o "$OUT/tones" --normalize --tileable
"$BIN" render examples/synthesis/render.toml -o "$OUT/still-life-synth.png"
