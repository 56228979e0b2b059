"""Start-up: commands import only what they use (measured with farm-bench in the docs)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = ("scipy", "skfem", "numba", "matplotlib", "meshio", "fem_beam")

_PROBE = """
import json, sys
from compare.cli import main
try:
    main({argv!r})
except SystemExit:
    pass
print(json.dumps(sorted({{m.split('.')[0] for m in sys.modules}})), file=sys.stderr)
"""


def _top_level_modules(argv: list[str], cwd) -> set[str]:
    done = subprocess.run([sys.executable, "-c", _PROBE.format(argv=argv)], cwd=cwd,
                          capture_output=True, text=True, timeout=120, check=True)
    return set(json.loads(done.stderr.strip().splitlines()[-1]))


@pytest.mark.parametrize("argv", [
    ["--help"],
    ["sweep", "--help"],
    ["frequencies", "--method", "amm", "--model", "foam", "--omega", "1", "--json"],
    ["frequencies", "--method", "amm", "--model", "tlam", "--omega", "2.5", "--full"],
])
def test_command_does_not_import_heavy_packages(argv, tmp_path):
    loaded = _top_level_modules(argv, tmp_path)
    assert "compare" in loaded  # the probe did run the command
    assert not loaded & set(HEAVY), f"{argv} imported {sorted(loaded & set(HEAVY))}"


def test_amm_frequency_sweep_does_not_import_heavy_packages(tmp_path):
    loaded = _top_level_modules(["sweep", "--kind", "frequencies", "--param", "omega=0:1:3",
                                 "--out", str(tmp_path / "s")], tmp_path)
    assert (tmp_path / "s" / "results.csv").exists()
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


def test_probe_sees_heavy_imports_when_they_happen(tmp_path):
    """The check can fail: the FE route does load scikit-fem."""
    loaded = _top_level_modules(["frequencies", "--method", "fe", "--model", "foam",
                                 "--elements", "20", "--count", "2"], tmp_path)
    assert "skfem" in loaded


def test_a_maneuver_does_not_import_scipy_integrate(tmp_path):
    # only --integrator scipy needs solve_ivp; the DOP853 tableau is read from its file
    # (importing it as a module pulled in scipy.integrate, ~0.14 s of every start)
    probe = ("import json, sys\nfrom compare.cli import main\n"
             "main(['simulate', 'torque', '--model', 'foam', '--modes', '3', '--t-end', '1', "
             "'--json'])\n"
             "print(json.dumps(sorted(m for m in sys.modules if m.startswith('scipy.'))), "
             "file=sys.stderr)")
    done = subprocess.run([sys.executable, "-c", probe], cwd=tmp_path, capture_output=True,
                          text=True, timeout=300, check=True)
    loaded = json.loads(done.stderr.strip().splitlines()[-1])
    assert "scipy.linalg" in loaded  # the probe sees scipy's submodules
    assert not [m for m in loaded if m.startswith("scipy.integrate")]
