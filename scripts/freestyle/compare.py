"""Precision and recall of one line drawing against another, with a pixel tolerance.

    python3 scripts/freestyle/compare.py OURS.png PEER.png [--tolerance 2] [--threshold 0.5]

A pixel is ink where its luminance is under `threshold` (0..1). Precision: the share of our
ink pixels within `tolerance` pixels of the peer's ink; recall: the share of the peer's ink
within `tolerance` of ours. Prints both.
"""
import argparse

import numpy as np
from PIL import Image


def ink(path, threshold):
    im = Image.open(path).convert("RGBA")
    a = np.asarray(im, dtype=np.float32) / 255.0
    # Over white, as both renders are drawn.
    rgb = a[..., :3] * a[..., 3:4] + (1.0 - a[..., 3:4])
    lum = rgb @ np.array([0.2126, 0.7152, 0.0722], dtype=np.float32)
    return lum < threshold


def near(mask, r):
    """Pixels within distance r of a set pixel (a disc dilation)."""
    out = np.zeros_like(mask)
    h, w = mask.shape
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            if dx * dx + dy * dy > r * r:
                continue
            ys = slice(max(0, dy), h + min(0, dy))
            yd = slice(max(0, -dy), h + min(0, -dy))
            xs = slice(max(0, dx), w + min(0, dx))
            xd = slice(max(0, -dx), w + min(0, -dx))
            out[yd, xd] |= mask[ys, xs]
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("ours")
    ap.add_argument("peer")
    ap.add_argument("--tolerance", type=int, default=2)
    ap.add_argument("--threshold", type=float, default=0.5)
    a = ap.parse_args()
    ours, peer = ink(a.ours, a.threshold), ink(a.peer, a.threshold)
    if ours.shape != peer.shape:
        raise SystemExit(f"sizes differ: {ours.shape} and {peer.shape}")
    precision = (ours & near(peer, a.tolerance)).sum() / max(ours.sum(), 1)
    recall = (peer & near(ours, a.tolerance)).sum() / max(peer.sum(), 1)
    print(f"precision {precision:.3f}  recall {recall:.3f}  "
          f"(ink pixels: ours {ours.sum()}, peer {peer.sum()}; tolerance {a.tolerance} px)")


main()
