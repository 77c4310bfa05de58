#!/bin/sh
# Makes the harbour's control paintings with shadetree's own tools, then renders the
# time-lapse and its GIF. Run from the repository root: sh examples/harbour/make.sh
# (SHADETREE=path/to/binary to use another build than target/release/shadetree).
set -e
B=${SHADETREE:-target/release/shadetree}
H=examples/harbour
P=$H/paintings
mkdir -p $P $H/frames

# The land's height image, rendered top-down.
$B render $H/hills.toml --quiet

# The recipe names the four paintings; until they exist, the transparent placeholder stands in.
for f in noon_sun noon_shade sunset_sun sunset_shade; do
    [ -f $P/$f.png ] || cp graphs/textures/unpainted.png $P/$f.png
done
# So does the projector's depth (the renders before step 2b use graphs that do not read it).
[ -f $P/depth.png ] || cp graphs/textures/unpainted.png $P/depth.png

# 1. The noon painting: the proxy scene through the projector (where the camera starts), in
#    flat strokes with dark contours and no light.
$B render $H/harbour.toml --graph $H/paint.shade --frames 0..0 --width 480 --height 300 \
    --spp 4 -o $P/noon_####.png --quiet
mv $P/noon_0000.png $P/noon_sun.png

# 2. Masks for per-region colour shifts: the sky (object 0), the sea (3), the land and the
#    quay (1..2), and the town: houses, roofs, doors, windows, boats and masts (4..57).
for m in sky:0:0 sea:3:3 land:1:2 town:4:57; do
    name=${m%%:*}; range=${m#*:}
    $B render $H/harbour.toml --graph $H/mask.shade --set object=${range%%:*} \
        --set upTo=${range##*:} --frames 0..0 --width 480 --height 300 --spp 4 \
        -o $P/mask_${name}_####.png --quiet
    mv $P/mask_${name}_0000.png $P/mask_$name.png
done

# 2b. What the projector saw: the distance along its axis (white 4, black 30), so a texel
#     stays on the surface it was painted on when the boats bob.
$B render $H/harbour.toml --graph $H/depth.shade --frames 0..0 --width 480 --height 300 \
    --spp 1 -o $P/depth_####.png --quiet
mv $P/depth_0000.png $P/depth.png

# The single-frame renders' manifests are not part of the paintings.
rm -f $P/*.frames.json $P/.*.frames.json.lock

# 3. The other three control paintings, by hue/saturation/value shifts and glazes (the
#    paper's Photoshop step, region by region): shade at noon; sun at sunset, where the town
#    takes a golden glaze (warmer and more saturated: the sunlit walls glow), the land a paler
#    one, the sky turns orange and the sea violet; shade at sunset, darker under a cool violet
#    glaze.
$B gen sunset $P/noon_sun.png -o $P/noon_shade.png --hue -15 --saturation -10% --value -45% \
    --mask $P/mask_sea.png --hue 15
$B gen sunset $P/noon_sun.png -o $P/sunset_sun.png \
    --mask $P/mask_town.png --saturation +30% --value +5% --glaze "#ffc080" \
    --mask $P/mask_land.png --saturation +10% --glaze "#ffd8a0" \
    --mask $P/mask_sky.png --hue 175 --saturation +10% --value -5% \
    --mask $P/mask_sea.png --hue 50 --value -10%
$B gen sunset $P/noon_sun.png -o $P/sunset_shade.png --hue -30 --saturation +10% --value -60% \
    --glaze "#d8d0ff" --mask $P/mask_sea.png --hue 60

# 4. The time-lapse: 48 frames from noon to sunset with every layer of each in an EXR, and
#    the GIF.
$B render $H/harbour.toml --exr $H/frames/layers_####.exr --quiet
$B gif $H/frames/harbour_*.png -o docs/images/harbour.gif --fps 12

# 5. The compositing route: the same 48 frames re-timed from their layers (another F curve,
#    no ray traced), into frames/retimed_####.png.
L=$H/frames/layers_####.exr
$B composite $H/retime.shade --layer T00=$L:T00 --layer T01=$L:T01 --layer T10=$L:T10 \
    --layer T11=$L:T11 --layer S=$L:sunlight --frames 0..47 --fps 23.5 \
    -o $H/frames/retimed_####.png --quiet
