#!/bin/sh
# The calanque from its inputs to its frames: rig the painting (the recipe and the four control
# paintings into rig/), render the 48 frames with their layers, composite them again, and make
# the GIF. Run from the repository root: sh examples/calanque/make.sh (SHADETREE=path/to/binary
# to use another build than target/release/shadetree). `python3 shapes.py` in this folder
# remakes depth.png and masks/ (they are committed; it needs Pillow).
set -e
B=${SHADETREE:-target/release/shadetree}
C=examples/calanque
$B rig $C/painting.jpg --depth $C/depth.png --masks $C/masks --near 2 --far 60 --fov 40 \
    --frames 48 --sunset left -o $C/rig --force
SHADETREE=$B sh $C/rig/make.sh
