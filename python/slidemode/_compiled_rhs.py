"""Compiled right-hand sides for :class:`slidemode.CallablePlant`: the address of a C function
the Rust simulator calls with no interpreter in the loop.

Three sources give one:

- a numba ``cfunc`` of the C signature below (checked against its numba signature);
- an ``@njit`` function ``rhs(t, x, u, w, dx)`` (``rhs(t, x, u, w, p, dx)`` with parameters) on
  float64 arrays, writing ``dx`` in place: slidemode compiles a ``cfunc`` around it once per
  (function, sizes) and keeps it;
- a ctypes function pointer (e.g. a function of a C library loaded with ``ctypes.CDLL``) whose
  ``argtypes`` and ``restype`` declare the signature.

The C signature (``p`` only when the plant declares parameters, in their declared order)::

    void rhs(double t, const double *x, const double *u, const double *w, const double *p, double *dx);

numba is optional (``pip install slidemode[numba]``): it is imported only when the callable is
already one of numba's, so a plain Python callable never needs it.
"""

from __future__ import annotations

import ctypes
import functools
import sys
from dataclasses import dataclass
from typing import Any, Optional


@dataclass(frozen=True)
class CompiledRhs:
    """A compiled function: its address, its number of arguments (5 or 6) and the object that
    owns the code (kept alive as long as this is)."""

    address: int
    arguments: int
    owner: Any


def compiled(rhs: Any, sizes: tuple[int, int, int, int]) -> Optional[CompiledRhs]:
    """The compiled form of ``rhs`` for a plant of ``sizes`` = (states, inputs, disturbances,
    parameters), or ``None`` for a plain Python callable (the slow path). Raises ``TypeError``
    for a compiled function whose signature is not the plant's."""
    arguments = 6 if sizes[3] else 5
    if isinstance(rhs, ctypes._CFuncPtr):  # type: ignore[attr-defined]
        return _from_ctypes(rhs, arguments)
    numba = sys.modules.get("numba")
    if numba is None:
        return None
    from numba.core.ccallback import CFunc
    from numba.core.dispatcher import Dispatcher

    if isinstance(rhs, CFunc):
        return _from_cfunc(rhs, arguments)
    if isinstance(rhs, Dispatcher):
        return _from_cfunc(_wrapped(rhs, *sizes), arguments)
    return None


def _signature_text(arguments: int) -> str:
    p = "const double *p, " if arguments == 6 else ""
    return f"void(double t, const double *x, const double *u, const double *w, {p}double *dx)"


def _from_ctypes(f: Any, arguments: int) -> CompiledRhs:
    pointer = ctypes.POINTER(ctypes.c_double)
    expected = [ctypes.c_double] + [pointer] * (arguments - 1)
    args = getattr(f, "argtypes", None)
    if args is None or list(args) != expected or f.restype is not None:
        raise TypeError(
            "a ctypes function as a plant's rhs must declare its C signature "
            f"{_signature_text(arguments)}: argtypes = [c_double] + [POINTER(c_double)] * "
            f"{arguments - 1} and restype = None (got argtypes {args}, restype {f.restype})"
        )
    address = ctypes.cast(f, ctypes.c_void_p).value
    return CompiledRhs(int(address or 0), arguments, f)


def _from_cfunc(f: Any, arguments: int) -> CompiledRhs:
    from numba import types

    pointer = types.CPointer(types.float64)
    expected = (types.float64,) + (pointer,) * (arguments - 1)
    sig = f._sig
    if tuple(sig.args) != expected or sig.return_type not in (types.void, types.none):
        raise TypeError(
            f"a numba cfunc as a plant's rhs must have the signature {_signature_text(arguments)}, "
            f"i.e. types.void(types.float64, {', '.join(['types.CPointer(types.float64)'] * (arguments - 1))}); "
            f"got {sig}"
        )
    return CompiledRhs(int(f.address), arguments, f)


@functools.lru_cache(maxsize=64)
def _wrapped(dispatcher: Any, states: int, inputs: int, disturbances: int, parameters: int) -> Any:
    """A cfunc that views the pointers as arrays and calls the @njit function on them."""
    from numba import carray, cfunc, types

    pointer = types.CPointer(types.float64)
    f = dispatcher
    if parameters:

        def with_parameters(t, x, u, w, p, dx):  # pragma: no cover - compiled by numba
            f(t, carray(x, states), carray(u, inputs), carray(w, disturbances), carray(p, parameters), carray(dx, states))

        return cfunc(types.void(types.float64, pointer, pointer, pointer, pointer, pointer), nopython=True)(with_parameters)

    def without(t, x, u, w, dx):  # pragma: no cover - compiled by numba
        f(t, carray(x, states), carray(u, inputs), carray(w, disturbances), carray(dx, states))

    return cfunc(types.void(types.float64, pointer, pointer, pointer, pointer), nopython=True)(without)
