#!/usr/bin/env python3
"""The calanque's hand-made depth and masks, from simple shapes chosen by looking at the
painting (Signac, La Calanque, 1906): a sky at the far distance, the sea a plane 1.5 below
the painter's eye, the wooded hill and its cliffs a slope coming nearer towards the bottom
right, the distant headland, the sailing boat and the rocks as flat cut-outs. Writes
depth.png (16-bit grey: white = near 2, black = far 60 along the view, as `shadetree rig
--near 2 --far 60` reads it) and masks/sky.png, masks/water.png, masks/sunlit.png, each of
the painting's 640 x 503 pixels. Needs Pillow. Run from this folder: python3 shapes.py
"""
from PIL import Image, ImageDraw

W, H = 640, 503
NEAR, FAR = 2.0, 60.0
TAN_V = 0.36397  # tan(40 degrees / 2): the rig's default vertical field of view
EYE = 1.5  # the painter's eye above the sea
SS = 4  # supersampling of the masks' edges

# Polygons in pixels of the 640-wide painting (x right, y down).
LAND = [(262, 300), (300, 255), (318, 205), (340, 150), (352, 95), (380, 62), (420, 68),
        (455, 40), (500, 18), (545, 0), (640, 0), (640, 503), (335, 503), (325, 448),
        (360, 432), (420, 402), (470, 388), (440, 372), (380, 362), (330, 332), (290, 312)]
HEADLAND = [(88, 268), (118, 253), (200, 249), (262, 254), (292, 262), (270, 276), (92, 274)]
SAIL = [(0, 132), (22, 124), (80, 108), (70, 160), (56, 232), (44, 300), (30, 342), (0, 348)]
HULL = [(0, 334), (102, 334), (96, 350), (62, 362), (0, 362)]
SMALL_BOAT = [(104, 288), (124, 283), (131, 300), (104, 303)]
ROCKS = [(224, 420), (258, 404), (300, 406), (332, 420), (326, 442), (238, 442)]
# Where the painting shows sunlight on the land: the hill's slope facing the sea, the pale
# cliff, the beach (the pines' blue and the rocks' violet below are its shade).
SUNLIT = [(262, 300), (300, 255), (330, 215), (400, 228), (470, 205), (520, 165), (600, 142),
          (640, 150), (640, 332), (560, 342), (560, 420), (430, 402), (380, 372), (330, 337),
          (290, 314)]


def mask(*polygons, minus=()):
    """A grey mask, white inside the polygons and outside `minus`, edges anti-aliased."""
    big = Image.new("L", (W * SS, H * SS), 0)
    d = ImageDraw.Draw(big)
    for p in polygons:
        d.polygon([(x * SS, y * SS) for x, y in p], fill=255)
    for p in minus:
        d.polygon([(x * SS, y * SS) for x, y in p], fill=0)
    return big.resize((W, H), Image.BOX)


def ray_y(row):
    """The height per unit distance of the ray through the centre of `row`."""
    return (1.0 - 2.0 * (row + 0.5) / H) * TAN_V


def sea_distance(row):
    r = ray_y(row)
    return EYE / -r if r < 0 else float("inf")


def land_distance(x, row):
    """The hill: 22 at its far foot (x 300) to 10 at the right edge, a slope rising away
    (farther up the painting, nearer down it), never below the sea (it meets the water at
    the shore)."""
    t = min(max((x - 300) / 340.0, 0.0), 1.0)
    d = (22.0 - 12.0 * t) * (0.7 + 0.6 * (1.0 - row / H))
    if row > 380:
        d = min(d, 10.0 - 5.5 * (row - 380) / 123.0)
    return min(d, 0.98 * sea_distance(row))


def main():
    things = [HEADLAND, SAIL, HULL, SMALL_BOAT, ROCKS]
    land = mask(LAND)
    cutouts = {id(p): mask(p) for p in things}
    below = mask([(0, H / 2), (W, H / 2), (W, H), (0, H)])
    water = mask([(0, 0), (W, 0), (W, H), (0, H)], minus=[LAND, *things])
    water = Image.composite(water, Image.new("L", (W, H), 0), below)
    sky = mask([(0, 0), (W, 0), (W, H / 2), (0, H / 2)], minus=[LAND, *things])
    # Sunlit: the lit slope and cliff, the boats, and all the water (the sea is in the sun).
    sunlit = mask(SUNLIT, SAIL, HULL, SMALL_BOAT)
    lit = sunlit.load()
    wat = water.load()
    for y in range(H):
        for x in range(W):
            lit[x, y] = max(lit[x, y], wat[x, y])

    flat = {id(HEADLAND): 50.0, id(SAIL): 10.0, id(HULL): 10.0, id(SMALL_BOAT): 30.0,
            id(ROCKS): 6.5}
    depth = Image.new("I;16", (W, H))
    dp = depth.load()
    lp = land.load()
    cp = {k: m.load() for k, m in cutouts.items()}
    for y in range(H):
        for x in range(W):
            d = FAR
            if y >= H / 2 and wat[x, y] > 127:
                d = min(sea_distance(y), FAR)
            if lp[x, y] > 127:
                d = land_distance(x, y)
            for p in things:
                if cp[id(p)][x, y] > 127:
                    d = min(flat[id(p)], 0.98 * sea_distance(y))
            grey = min(max((FAR - d) / (FAR - NEAR), 0.0), 1.0)
            dp[x, y] = round(grey * 65535)
    depth.save("depth.png")
    sky.save("masks/sky.png")
    water.save("masks/water.png")
    sunlit.save("masks/sunlit.png")


if __name__ == "__main__":
    main()
