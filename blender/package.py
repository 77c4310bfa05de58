"""Packs the add-on into a zip that Blender's "Install from Disk" takes, with the shadetree
module inside (a wheel for this platform, unpacked into ``shadetree_blender/_vendor``).

    python blender/package.py --wheel target/wheels/shadetree-*.whl -o shadetree-blender.zip
"""

import argparse
import sys
import zipfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ADDON = HERE / "shadetree_blender"


def pack(wheel: Path, out: Path) -> Path:
    tmp = out.with_name(out.name + ".part")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for f in sorted(ADDON.rglob("*")):
            if f.is_file() and "__pycache__" not in f.parts and "_vendor" not in f.parts:
                z.write(f, f"shadetree_blender/{f.relative_to(ADDON)}")
        with zipfile.ZipFile(wheel) as w:
            for info in w.infolist():
                # The module and its stubs; the wheel's metadata folder is not needed.
                if info.filename.startswith("shadetree/") and not info.is_dir():
                    z.writestr(f"shadetree_blender/_vendor/{info.filename}", w.read(info))
    tmp.replace(out)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--wheel", type=Path, required=True, help="the shadetree wheel for this platform")
    ap.add_argument("-o", "--output", type=Path, default=Path("shadetree-blender.zip"))
    a = ap.parse_args(argv)
    if not a.wheel.is_file():
        sys.exit(f"error: no wheel at {a.wheel} (build one: maturin build -m python/Cargo.toml)")
    print(f"wrote {pack(a.wheel, a.output)}")


if __name__ == "__main__":
    main()
