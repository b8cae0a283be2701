"""The C ABI (crates/slidemode-ffi) from a second language: Python through ctypes. A law made
from the TOML of a scenario's [controller.law] steps exactly as slidemode.blocks.Law does, and
bad input comes back as an error code with a message. The library is the one `scripts/test`
builds (SLIDEMODE_FFI_LIB; else target/debug/libslidemode_ffi.so of the checkout)."""

from __future__ import annotations

import ctypes
import os
import sys
from pathlib import Path

import numpy as np
import pytest

import slidemode

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[2]
LIBRARY = Path(os.environ.get("SLIDEMODE_FFI_LIB", ROOT / "target" / "debug" / "libslidemode_ffi.so"))


class Error(ctypes.Structure):
    _fields_ = [("code", ctypes.c_int32), ("message", ctypes.c_char * 256)]


class LawInput(ctypes.Structure):
    _fields_ = [(n, ctypes.c_double) for n in ("error", "error_rate", "reference_rate", "reference_acceleration")]


@pytest.fixture(scope="module")
def abi():
    if not LIBRARY.exists():
        pytest.skip(f"no C ABI library at {LIBRARY} (cargo build -p slidemode-ffi, or set SLIDEMODE_FFI_LIB)")
    lib = ctypes.CDLL(str(LIBRARY))
    lib.slidemode_law_new.argtypes = [ctypes.c_char_p, ctypes.c_double, ctypes.POINTER(Error)]
    lib.slidemode_law_new.restype = ctypes.c_void_p
    lib.slidemode_law_step.argtypes = [ctypes.c_void_p, ctypes.POINTER(LawInput), ctypes.POINTER(ctypes.c_double), ctypes.POINTER(Error)]
    lib.slidemode_law_step.restype = ctypes.c_int32
    lib.slidemode_law_output.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.POINTER(ctypes.c_double), ctypes.POINTER(Error)]
    lib.slidemode_law_output.restype = ctypes.c_int32
    lib.slidemode_law_free.argtypes = [ctypes.c_void_p]
    lib.slidemode_law_free.restype = None
    return lib


def test_a_law_from_a_scenarios_toml_steps_as_the_python_block(abi):
    scenario = tomllib.loads((ROOT / "scenarios" / "mass_spring_damper_super_twisting.toml").read_text())
    table = dict(scenario["controller"]["law"])
    ts = scenario["controller"]["sample_time"]
    text = "\n".join(f"{k} = {slidemode._toml.value(v)}" for k, v in table.items())
    err = Error()
    law = abi.slidemode_law_new(text.encode(), ts, ctypes.byref(err))
    assert law, err.message.decode()
    kind = table.pop("kind")
    block = slidemode.blocks.Law(kind, ts, **{k: (v[0] if isinstance(v, list) else v) for k, v in table.items()})
    t = np.arange(3000) * ts
    e, de = 0.05 * np.exp(-t) * np.cos(9 * t), -0.05 * np.exp(-t) * (np.cos(9 * t) + 9 * np.sin(9 * t))
    u = ctypes.c_double()
    sigma = ctypes.c_double()
    for k in range(t.size):
        code = abi.slidemode_law_step(law, ctypes.byref(LawInput(e[k], de[k], 0.0, 0.0)), ctypes.byref(u), ctypes.byref(err))
        assert code == 0, err.message.decode()
        expected = block.step(e[k], de[k], 0.0, 0.0)
        assert u.value == expected["u"]
        assert abi.slidemode_law_output(law, b"sliding_variable", ctypes.byref(sigma), ctypes.byref(err)) == 0
        assert sigma.value == expected["sliding_variable"]
    abi.slidemode_law_free(law)


def test_bad_input_is_a_code_with_a_message(abi):
    err = Error()
    assert not abi.slidemode_law_new(b'kind = "super_twisting"\nk1 = -1.0', 1e-3, ctypes.byref(err))
    assert err.code == 2 and b"k2" in err.message, err.message
    law = abi.slidemode_law_new(b'kind = "pid"\nkp = 2.0\nkd = 0.0', 1e-3, ctypes.byref(err))
    assert law, err.message
    u = ctypes.c_double(7.0)
    code = abi.slidemode_law_step(law, ctypes.byref(LawInput(float("nan"), 0.0, 0.0, 0.0)), ctypes.byref(u), ctypes.byref(err))
    assert code == 3 and b"not finite" in err.message and u.value == 7.0
    assert abi.slidemode_law_step(law, ctypes.byref(LawInput(1.0, 0.0, 0.0, 0.0)), ctypes.byref(u), None) == 0
    assert u.value == -2.0
    abi.slidemode_law_free(law)
