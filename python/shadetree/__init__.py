"""shadetree from Python: check, evaluate, test and render shade trees.

Every function runs the shadetree library itself (the Rust crate behind the ``shadetree``
command), under the command's rules: files are read only inside the folders of the files you
name (their project root) and ``allow_paths``; requests are held to the resource budget unless
``no_limits=True``. Failures raise :class:`ShadetreeError` subclasses whose text (and
``diagnostics`` attribute) is what the command prints.
"""

from __future__ import annotations

import math
import os
from typing import Any, Iterable, Mapping, Sequence, Union

from . import _native
from ._native import (
    BudgetError,
    InputError,
    InternalError,
    RenderError,
    ShadetreeError,
    UsageError,
)

__version__ = _native.__version__

__all__ = [
    "check",
    "eval",
    "test",
    "nodes",
    "render",
    "read_exr",
    "ShadetreeError",
    "InputError",
    "UsageError",
    "BudgetError",
    "RenderError",
    "InternalError",
]

PathLike = Union[str, "os.PathLike[str]"]


def _path(p: Any, what: str) -> str:
    if isinstance(p, (str, os.PathLike)):
        return os.fspath(p)
    raise TypeError(f"{what} must be a path (str or os.PathLike), not {type(p).__name__}")


def _paths(ps: Any, what: str) -> list:
    if isinstance(ps, (str, os.PathLike)):
        return [_path(ps, what)]
    if isinstance(ps, Iterable):
        return [_path(p, what) for p in ps]
    raise TypeError(f"{what} must be a path or a list of paths, not {type(ps).__name__}")


def _number(x: Any, where: str) -> str:
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise TypeError(f"{where}: a component must be a number, not {type(x).__name__}")
    return repr(float(x)) if isinstance(x, float) else str(x)


def _literal(value: Any, where: str) -> str:
    """A Python value written as the command line writes it (``--set NAME=VALUE``)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        # repr is the shortest text that reads back as the same number; nan and inf stay
        # words, which the library refuses with its own message.
        return repr(value) if math.isfinite(value) else str(value)
    if isinstance(value, str):
        return value
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if isinstance(value, (tuple, list)) and len(value) in (2, 3):
        parts = ", ".join(_number(x, where) for x in value)
        return f"vec{len(value)}({parts})"
    raise TypeError(
        f"{where}: {type(value).__name__} is not a value shadetree takes "
        "(a number, bool, str, or a tuple of 2 or 3 numbers)"
    )


def _pairs(values: Any, what: str) -> list:
    if values is None:
        return []
    if not isinstance(values, Mapping):
        raise TypeError(f"{what} must be a dict of NAME: VALUE, not {type(values).__name__}")
    out = []
    for name, value in values.items():
        if not isinstance(name, str):
            raise TypeError(f"{what}: names are strings, not {type(name).__name__}")
        out.append((name, _literal(value, f"{what}[{name!r}]")))
    return out


def _shade_files(paths: list) -> list:
    """Each folder replaced by the ``.shade`` files below it, sorted (as the command does);
    folders reached through a symlink are not entered."""
    out = []
    for p in paths:
        if not os.path.isdir(p):
            out.append(p)
            continue
        found = []
        for root, dirs, files in os.walk(p, followlinks=False):
            found += [os.path.join(root, f) for f in files if f.endswith(".shade")]
        out += sorted(found)
    return out


def check(paths: Union[PathLike, Sequence[PathLike]], allow_paths: Sequence[PathLike] = ()) -> list:
    """Every diagnostic ``shadetree check PATHS`` reports, as dicts with ``severity``
    (``"error"``/``"warning"``), ``file``, ``line``, ``column``, ``code``, ``message``,
    ``hint`` and ``rendered`` (the text the command prints). An empty list: all is well."""
    files = _shade_files(_paths(paths, "paths"))
    missing = [f for f in files if not os.path.exists(f)]
    if missing:
        raise InputError(f"`{missing[0]}` does not exist")
    return _native.check(files, _paths(allow_paths, "allow_paths"))


def eval(
    path: PathLike,
    given: Mapping[str, Any] | None = None,
    set: Mapping[str, Any] | None = None,
    shader: str | None = None,
    allow_paths: Sequence[PathLike] = (),
    no_limits: bool = False,
) -> dict:
    """The graph's outputs at one shading point, as ``shadetree eval --json`` gives them: a
    dict of floats and tuples. ``given`` sets context values (``{"facing": 0.5, "uv": (0.2,
    0.8)}``), ``set`` overrides parameters, ``shader`` picks one of a file's shaders."""
    if shader is not None and not isinstance(shader, str):
        raise TypeError(f"shader must be a str, not {type(shader).__name__}")
    return _native.eval(
        _path(path, "path"),
        _pairs(given, "given"),
        _pairs(set, "set"),
        shader,
        _paths(allow_paths, "allow_paths"),
        bool(no_limits),
    )


def test(paths: Union[PathLike, Sequence[PathLike]], allow_paths: Sequence[PathLike] = ()) -> list:
    """Runs every ``test`` block of the files (folders: every ``.shade`` below them). One
    dict per test: ``file``, ``line``, ``name``, ``passed``, ``failures`` (``line``,
    ``source``, ``expected``, ``actual``, ``within``) and ``error`` (a file or test that
    does not build, rendered)."""
    files = _shade_files(_paths(paths, "paths"))
    missing = [f for f in files if not os.path.exists(f)]
    if missing:
        raise InputError(f"`{missing[0]}` does not exist")
    return _native.test(files, _paths(allow_paths, "allow_paths"))


def nodes() -> list:
    """The node registry: one dict per node with ``name``, ``aliases``, ``category``,
    ``summary``, ``doc``, ``reference`` (``shadetree nodes NAME``'s text), ``inputs`` and
    ``outputs`` (``name``, ``type``, ``default``, ``doc``) and ``variadic``."""
    return _native.nodes()


def _optional_int(v: Any, name: str):
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, int):
        raise TypeError(f"{name} must be an int, not {type(v).__name__}")
    if v < 0:
        raise UsageError(f"--{name} must be at least 1")
    if v >= 2**32:
        raise BudgetError(f"--{name} {v} is over any budget; the largest is {2**32 - 1}")
    return v


def render(
    scene: PathLike,
    graph: PathLike | None = None,
    set: Mapping[str, Any] | None = None,
    width: int | None = None,
    height: int | None = None,
    spp: int | None = None,
    time: float | None = None,
    aovs: Sequence[str] = (),
    seed: int | None = None,
    threads: int | None = None,
    camera: Union[str, int, None] = None,
    allow_paths: Sequence[PathLike] = (),
    no_limits: bool = False,
    progress=None,
) -> dict:
    """Renders ``scene`` (a glTF or a recipe ``.toml``) as ``shadetree render`` does and
    returns numpy arrays: ``"Ci"`` is (H, W, 4) float32 linear premultiplied RGBA, row 0 at
    the top, the very values of the command's ``--exr``; each AOV (``aovs=["depth",
    "normal", ...]``) and other graph output is (H, W, C), or (H, W) for one channel.

    The GIL is released while it renders; Ctrl-C cancels it (``KeyboardInterrupt``).
    ``progress(done, total)``, called from the calling thread as tiles finish, cancels the
    render by returning true (``RenderError``)."""
    if isinstance(aovs, str):
        aovs = [a for a in aovs.split(",") if a]
    for a in aovs:
        if not isinstance(a, str):
            raise TypeError(f"aovs must be names (str), not {type(a).__name__}")
    if time is not None:
        if isinstance(time, bool) or not isinstance(time, (int, float)):
            raise TypeError(f"time must be a number, not {type(time).__name__}")
        time = float(time)
    if camera is not None and not isinstance(camera, (str, int)):
        raise TypeError(f"camera must be a name or an index, not {type(camera).__name__}")
    if progress is not None and not callable(progress):
        raise TypeError("progress must be callable as progress(done, total)")
    return _native.render(
        _path(scene, "scene"),
        None if graph is None else _path(graph, "graph"),
        _pairs(set, "set"),
        _optional_int(width, "width"),
        _optional_int(height, "height"),
        _optional_int(spp, "spp"),
        time,
        list(aovs),
        _optional_int(seed, "seed"),
        _optional_int(threads, "threads"),
        None if camera is None else str(camera),
        _paths(allow_paths, "allow_paths"),
        bool(no_limits),
        progress,
    )


def read_exr(path: PathLike, allow_paths: Sequence[PathLike] = ()) -> dict:
    """Every layer of an EXR (``shadetree render --exr``'s) as :func:`render` returns them."""
    return _native.read_exr(_path(path, "path"), _paths(allow_paths, "allow_paths"))
