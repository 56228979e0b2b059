"""Cold and warm start of the compiled maneuvers: fresh processes, an empty numba cache.

One short maneuver on every compiled path (simplified in modal and in assumed-mode
coordinates, full with the axial field integrated and condensed, residual; free hub and
prescribed hub) in a new Python process whose ``NUMBA_CACHE_DIR`` is an empty folder: its
CPU time (user + system, ``resource.getrusage``) is what a first run costs. The same script
again with the now filled cache is the warm start, and ``python -c "import numpy"`` the floor
any Python program pays.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass

__all__ = ["StartTiming", "start_timing", "PATHS_SCRIPT"]

_CPU = ("import resource; r = resource.getrusage(resource.RUSAGE_SELF); "
        "cpu = r.ru_utime + r.ru_stime")

PATHS_SCRIPT = f"""
import json
import amm
from amm import compiled, kernels
from amm.maneuvers import SpinUp, TorqueSlew
from amm.simulation import simulate
sat = amm.PAPER_SATELLITE
for maneuver in (TorqueSlew(300.0, 15.0), SpinUp(1.0, 20.0)):
    simulate(sat, maneuver, "foam", 0.5, samples=5)
    simulate(sat, maneuver, "foam", 0.5, samples=5, coordinates="assumed")
    simulate(sat, maneuver, "foam", 0.05, full=True, samples=5)
    simulate(sat, maneuver, "foam", 0.5, full=True, axial="quasi-static", samples=5)
    simulate(sat, maneuver, "foam", 0.5, modes=8, method="residual", samples=5)
{_CPU}
specializations = {{f.__name__: len(f.signatures) for f in (kernels.rhs, compiled.integrate)}}
print(json.dumps({{"cpu_s": cpu, "specializations": specializations}}))
"""


@dataclass(frozen=True)
class StartTiming:
    """CPU seconds of fresh processes: every maneuver path cold and warm, numpy alone."""

    cold_cpu_s: float
    warm_cpu_s: float
    numpy_cpu_s: float
    specializations: dict

    @property
    def cold_over_numpy(self) -> float:
        return self.cold_cpu_s / self.numpy_cpu_s


def _run(script: str, cache: str) -> dict:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache)
    out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True,
                         text=True, check=True, timeout=600).stdout
    return json.loads(out.strip().splitlines()[-1])


def start_timing(repeat: int = 2) -> StartTiming:
    """Best of ``repeat`` cold starts (each with its own empty cache), then warm and numpy."""
    cold, warm, specializations = [], [], {}
    numpy_script = f"import json, numpy\n{_CPU}\nprint(json.dumps({{'cpu_s': cpu}}))"
    for _ in range(repeat):
        with tempfile.TemporaryDirectory(prefix="numba-cache-") as cache:
            first = _run(PATHS_SCRIPT, cache)
            cold.append(first["cpu_s"])
            specializations = first["specializations"]
            warm.append(_run(PATHS_SCRIPT, cache)["cpu_s"])
    numpy_cpu = min(_run(numpy_script, tempfile.gettempdir())["cpu_s"] for _ in range(3))
    return StartTiming(min(cold), min(warm), numpy_cpu, specializations)
