"""Shared test setup: the example FMUs the shipped ``scenarios/fmu_*.toml`` name
(``target/fmu/NAME.fmu``), built here as the Rust tests build them (``examples/fmu/NAME``:
one C file and its modelDescription, compiled with the system C compiler) when absent."""

from __future__ import annotations

import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = ROOT / "target" / "fmu"


def build_example_fmu(name: str, out_dir: Path = FMU_DIR) -> Path:
    """``out_dir/NAME.fmu`` from ``examples/fmu/NAME`` (binaries/linux64 for FMI 2.0,
    binaries/x86_64-linux for 3.0)."""
    source = ROOT / "examples" / "fmu" / name
    platform = "x86_64-linux" if 'fmiVersion="3.0"' in (source / "modelDescription.xml").read_text() else "linux64"
    out_dir.mkdir(parents=True, exist_ok=True)
    work = out_dir / f"{name}.build.py{os.getpid()}"
    library = work / f"{name}.so"
    work.mkdir(parents=True, exist_ok=True)
    cc = os.environ.get("CC", "cc")
    subprocess.run([cc, "-O2", "-fPIC", "-shared", "-Wall", "-o", str(library), str(source / f"{name}.c"), "-lm"], check=True)
    partial = out_dir / f"{name}.fmu.py{os.getpid()}.partial"
    with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(source / "modelDescription.xml", "modelDescription.xml")
        z.write(library, f"binaries/{platform}/{name}.so")
    os.replace(partial, out_dir / f"{name}.fmu")
    shutil.rmtree(work, ignore_errors=True)
    return out_dir / f"{name}.fmu"


@pytest.fixture(scope="session", autouse=True)
def example_fmus():
    """The example pendulum FMU (FMI 2.0; pendulum3.fmu beside it is FMI 3.0), built once per
    session if the Rust tests have not."""
    for name in ("pendulum", "pendulum3"):
        if not (FMU_DIR / f"{name}.fmu").exists() and shutil.which(os.environ.get("CC", "cc")) is not None:
            build_example_fmu(name)
    return FMU_DIR / "pendulum.fmu"
