"""The compiled part of shadetree (Rust, pyo3); use the functions of ``shadetree`` itself,
which check and convert their arguments first."""

from typing import Any, Callable, Optional, Sequence

import numpy as np
import numpy.typing as npt

__version__: str

class ShadetreeError(Exception):
    """Every error of shadetree; ``diagnostics`` is the report the CLI prints."""

    diagnostics: str

class InputError(ShadetreeError): ...
class UsageError(ShadetreeError): ...
class BudgetError(ShadetreeError): ...
class RenderError(ShadetreeError): ...
class InternalError(ShadetreeError): ...

Diagnostic = dict[str, Any]
Arrays = dict[str, npt.NDArray[np.float32]]

def check(paths: Sequence[str], allow_paths: Sequence[str] = ...) -> list[Diagnostic]: ...
def test(paths: Sequence[str], allow_paths: Sequence[str] = ...) -> list[dict[str, Any]]: ...
def eval(
    path: str,
    given: Sequence[tuple[str, str]] = ...,
    set: Sequence[tuple[str, str]] = ...,
    shader: Optional[str] = ...,
    allow_paths: Sequence[str] = ...,
    no_limits: bool = ...,
) -> dict[str, float | tuple[float, ...]]: ...
def nodes() -> list[dict[str, Any]]: ...
def render(
    scene: str,
    graph: Optional[str] = ...,
    set: Sequence[tuple[str, str]] = ...,
    width: Optional[int] = ...,
    height: Optional[int] = ...,
    spp: Optional[int] = ...,
    time: Optional[float] = ...,
    aovs: Sequence[str] = ...,
    seed: Optional[int] = ...,
    threads: Optional[int] = ...,
    camera: Optional[str] = ...,
    allow_paths: Sequence[str] = ...,
    no_limits: bool = ...,
    progress: Optional[Callable[[int, int], Any]] = ...,
) -> Arrays: ...
def read_exr(path: str, allow_paths: Sequence[str] = ...) -> Arrays: ...
def last_render_seconds() -> float: ...
def panic_for_test() -> None: ...
