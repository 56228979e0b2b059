"""Regressions of the last hostile CLI audit (experiments/audit_cli.py): a run too short for
the integrators, a bench output refused only after the run, stdout that cannot be written,
matplotlib's cache warning, and a sweep too large to finish. Each test failed before its fix."""

from __future__ import annotations

import pytest

from compare.cli import main


def _refused(capsys, argv, *messages):
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == 2, err
    assert "Traceback" not in out + err and err.count("\n") == 1, err
    for message in messages:
        assert message in err, err
    return err


# ---------------------------------------------------------------- the shortest run


def test_the_shortest_run_is_one_constant():
    import amm.simulation
    from compare.scenes.case import MIN_T_END_S

    assert MIN_T_END_S == amm.simulation.MIN_T_END_S


@pytest.mark.parametrize("t_end", ["1e-300", "1e-10", "0"])
def test_simulate_refuses_a_t_end_below_the_step_floor(capsys, t_end):
    # was exit 1 "step size collapsed", after ~10 s of selection runs
    _refused(capsys, ["simulate", "torque", "--model", "foam", "--t-end", t_end],
             "--t-end must be >= 1e-09 s", f"got {float(t_end)!r}")


def test_simulate_api_refuses_a_t_end_below_the_step_floor():
    import amm
    from amm.maneuvers import TorqueSlew
    from amm.simulation import simulate

    with pytest.raises(ValueError, match=r"t_end_s must be >= 1e-09 s"):
        simulate(amm.PAPER_SATELLITE, TorqueSlew(), "foam", t_end_s=1e-300, modes=1)


@pytest.mark.parametrize("method", ["compiled", "exponential"])
def test_the_shortest_run_and_a_tail_shorter_than_the_floor_are_flown(method):
    """1e-9 s is honoured by both adaptive integrators; a run ending 1e-12 s after the
    maneuver (its own segment, once "step size collapsed") is flown as one segment."""
    import amm
    from amm.maneuvers import TorqueSlew
    from amm.simulation import MIN_T_END_S, simulate

    slew = TorqueSlew(300.0, 1.0)
    for t_end in (MIN_T_END_S, 1.0 + 1e-12):
        run = simulate(amm.PAPER_SATELLITE, slew, "foam", t_end_s=t_end, modes=1,
                       method=method, samples=3)
        assert run.status == "ok", (t_end, run.stop_reason)
        assert run.t_s[-1] == t_end and run.t_stop_s == t_end


def test_sweep_refuses_a_t_end_below_the_step_floor(tmp_path, capsys):
    _refused(capsys, ["sweep", "--param", "t_end=1e-12,1", "--out", str(tmp_path / "s")],
             "--param t_end: values must be >= 1e-09 s, got 1e-12")
    assert not (tmp_path / "s").exists()


def test_a_scene_t_end_below_the_step_floor_is_refused(tmp_path, capsys):
    from compare.scenes.parse import SceneError, load_case  # noqa: F401

    scene = tmp_path / "s.toml"
    scene.write_text(_SCENE.format(t_end="1e-12"))
    _refused(capsys, ["run", str(scene), "--out", str(tmp_path / "r")],
             "t_end_s must be >= 1e-09, got 1e-12")
    assert not (tmp_path / "r").exists()


_SCENE = """[beam]
length = 10.0
area = 7.3025e-5
second_moment = 8.0265e-9
density = 2653.8
youngs_modulus = 6.9268e10
[hub]
radius = 1.0
inertia = 500.0
[[analysis]]
kind = "torque-slew"
name = "short"
peak_torque_n_m = 300.0
period_s = 15.0
t_end_s = {t_end}
"""
