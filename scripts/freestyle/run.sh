#!/usr/bin/env bash
# strokes(...) against Blender Freestyle on glTF scenes of ../shared/assets: each scene drawn
# by both from one camera (silhouette, crease at 134.43 degrees, border, material boundary,
# 1.5 px), then precision and recall of the ink with a 2-pixel tolerance.
#
#   bash scripts/freestyle/run.sh            (from the project root; writes under target/freestyle)
#
# Needs the Blender Python module (pip install "bpy<5", Python 3.11) and a release build.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
assets=$root/../shared/assets/gltf
out=$root/target/freestyle
mkdir -p "$out"
bin=$root/target/release/shadetree
[ -x "$bin" ] || cargo build --release --manifest-path "$root/Cargo.toml"
cat > "$out/lines.shade" <<'SHADE'
shader lines() {
    out color Ci = lerp(rgb(1, 1, 1), rgb(0, 0, 0), strokes(material: true))
}
SHADE
scene() { # name file "eye" "at" fov
    local name=$1 file=$2 eye=$3 at=$4 fov=$5
    cat > "$out/$name.toml" <<TOML
gltf = "$file"
width = 480
height = 360
spp = 4
background = [1, 1, 1]
[shading]
graph = "lines.shade"
[camera]
position = [${eye// /, }]
look_at = [${at// /, }]
fov = $fov
TOML
    "$bin" render "$out/$name.toml" --allow-path "$assets" -o "$out/$name.shadetree.png" --quiet
    # shellcheck disable=SC2086
    python3 "$root/scripts/freestyle/render.py" "$file" "$out/$name.freestyle.png" \
        --eye $eye --at $at --fov "$fov" --size 480 360 > "$out/$name.blender.log" 2>&1
    printf '%-16s ' "$name"
    python3 "$root/scripts/freestyle/compare.py" "$out/$name.shadetree.png" "$out/$name.freestyle.png"
}
scene suzanne "$assets/Suzanne/glTF/Suzanne.gltf" "1.6 0.9 3.4" "0 0 0" 38
scene box "$assets/Box/glTF/Box.gltf" "1.6 1.2 2.0" "0 0 0" 40
scene orientation "$assets/OrientationTest/glTF-Binary/OrientationTest.glb" "14 10 24" "0 0 0" 40
