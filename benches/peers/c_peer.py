"""The scalar C peer: ``benches/closed_form.c`` (a loop over the samples with libm sin/cos,
timed inside C with clock_gettime), built here with the system C compiler and loaded with
ctypes."""

from __future__ import annotations

import ctypes
import subprocess
from dataclasses import dataclass
from pathlib import Path

from peers.cases import LAW, Coeffs, FloatArray, Plat

#: benches/, where closed_form.c lives.
BENCHES = Path(__file__).resolve().parent.parent


class _CCoeffs(ctypes.Structure):
    _fields_ = [(n, ctypes.c_double) for n in ("a11", "a12", "a22", "k1", "k2")]


class _CPlatform(ctypes.Structure):
    _fields_ = [(n, ctypes.c_double) for n in ("omega", "omega_dot", "radius", "gx", "gy")]


class _CLaw(ctypes.Structure):
    _fields_ = [(n, ctypes.c_double) for n in ("a1", "a2", "w0")]


@dataclass
class CPeer:
    """closed_form.c, compiled and loaded."""

    lib: ctypes.CDLL
    command: str
    compiler: str

    def run(self, k: Coeffs, p: Plat, t: FloatArray, m1: FloatArray, m2: FloatArray) -> float:
        """Torques of the law at ``t`` into ``m1``, ``m2``; returns the loop's own time (s)."""
        dp = ctypes.POINTER(ctypes.c_double)
        fn = self.lib.rr_inverse_cycloidal_timed
        fn.restype = ctypes.c_double
        return fn(
            ctypes.c_size_t(t.size), t.ctypes.data_as(dp),
            ctypes.byref(_CCoeffs(k.a11, k.a12, k.a22, k.k1, k.k2)),
            ctypes.byref(_CPlatform(p.omega, p.omega_dot, p.radius, p.gx, p.gy)),
            ctypes.byref(_CLaw(*LAW)), m1.ctypes.data_as(dp), m2.ctypes.data_as(dp),
        )


def build_c_peer(workdir: Path, cc: str, cflags: list[str]) -> CPeer:
    """Compiles closed_form.c into a shared library in ``workdir``."""
    lib = workdir / "libclosed_form.so"
    cmd = [cc, *cflags, "-shared", "-fPIC", "-o", str(lib), str(BENCHES / "closed_form.c"), "-lm"]
    subprocess.run(cmd, check=True)
    version = subprocess.run([cc, "--version"], capture_output=True, text=True).stdout
    return CPeer(ctypes.CDLL(str(lib)), " ".join([Path(cc).name, *cflags, "-shared", "-fPIC",
                                                  "closed_form.c", "-lm"]),
                 version.splitlines()[0] if version else cc)
