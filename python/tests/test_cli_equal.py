"""Results equal to the command line's for the same configuration, to the last digit of the CSV."""

import csv
import io
import json
import math
import random

import numpy as np
import pytest

import smasim

# wall time differs from run to run; every other figure is deterministic
VOLATILE = {"wall_time_s"}


def _summary_equal(py, cli):
    assert set(py) == set(cli)
    for k in py:
        if k not in VOLATILE:
            assert py[k] == cli[k], k


CASES = [
    ("prototype", []),
    ("prototype", ["actuator.notches=7", "drive.current=5 A"]),
    ("fig2-fibre", []),
    ("flexinol-weight", ["simulation.duration=0.5 s"]),
]


@pytest.mark.parametrize("name,sets", CASES)
def test_simulate_trace_csv_equals_cli(cli, tmp_path, name, sets):
    """The trace.csv text from the Python result equals the CLI's byte for byte, and summary.json
    equals the Python summary (all but the wall time)."""
    args = ["simulate", "--example", name, "--no-plots", "--out", tmp_path]
    for s in sets:
        args += ["--set", s]
    cli(*args)
    res = smasim.example(name, set=sets).simulate()
    cli_csv = (tmp_path / "trace.csv").read_text()
    assert res.to_csv() == cli_csv
    # the header is trace.csv's, the arrays hold the CSV's numbers exactly
    rows = list(csv.reader(io.StringIO(cli_csv)))
    assert rows[0] == res.columns == list(res.trace)
    for j, c in enumerate(rows[0]):
        assert np.array_equal(res.trace[c], np.array([float(r[j]) for r in rows[1:]]))
    _summary_equal(res.summary, json.loads((tmp_path / "summary.json").read_text()))


def test_simulate_from_file_with_set_equals_cli(cli, root, tmp_path):
    """A file loaded with `set` (dict form) gives the CLI's `CONFIG --set` output."""
    path = root / "examples" / "prototype.toml"
    cli("simulate", path, "--set", "drive.current=5.5 A", "--no-plots", "--out", tmp_path)
    res = smasim.load(path, set={"drive.current": "5.5 A"}).simulate()
    assert res.name == "prototype"
    assert res.to_csv() == (tmp_path / "trace.csv").read_text()
    _summary_equal(res.summary, json.loads((tmp_path / "summary.json").read_text()))


def test_check_equals_cli(cli):
    """check() is `smasim check --json`."""
    p = cli("check", "--example", "prototype", "--json")
    assert smasim.example("prototype").check() == json.loads(p.stdout)


def test_sweep_equals_cli_csv(cli, tmp_path):
    """sweep() gives sweep.csv's columns and numbers."""
    cli("sweep", "--example", "prototype", "--vary", "actuator.notches=6..8:3",
        "--metric", "max_force,gain", "--out", tmp_path)
    out = smasim.sweep(smasim.example("prototype"), "actuator.notches=6..8:3", "max_force,gain")
    rows = list(csv.reader(io.StringIO((tmp_path / "sweep.csv").read_text())))
    assert rows[0] == list(out)
    for i, r in enumerate(rows[1:]):
        for j, k in enumerate(rows[0][:-1]):
            assert smasim.format_f64(out[k][i]) == r[j]
        assert (out["error"][i] or "") == r[-1]


def test_curves_equals_cli_json(cli):
    """curves() holds `smasim curves --json`'s points."""
    p = cli("curves", "--example", "prototype", "--fractions", "0,0.5,1", "--json",
            "--out", "target/py-curves")
    want = json.loads(p.stdout)["curves"]
    got = smasim.curves(smasim.example("prototype"), fractions=[0, 0.5, 1])
    assert len(got) == len(want)
    for g, w in zip(got, want):
        assert g["curve_fraction"] == w["martensite_fraction"]
        for k in ("displacement_m", "force_N", "strain", "stress_Pa", "martensite_fraction"):
            assert g[k].tolist() == [pt[k] for pt in w["points"]]


def test_compare_equals_cli_json(cli):
    """compare() is `smasim compare --json`."""
    p = cli("compare", "--diameter", "6 mm", "--length", "13 mm", "--stroke", "3 mm", "--json",
            "--out", "target/py-compare")
    got = smasim.compare(diameter="6 mm", length="13 mm", stroke="3 mm")
    assert got == json.loads(p.stdout)


def test_compare_with_a_force_a_flow_and_si_numbers_equals_cli_json(cli):
    """compare() with numbers in SI, a required force and a cross flow is the CLI's, and refuses
    what it refuses (a fibre given twice, as "100 um" and 1e-4 m)."""
    p = cli("compare", "--diameter", "6 mm", "--length", "13 mm", "--stroke", "3 mm",
            "--force", "2 N", "--flow-speed", "2 m/s", "--fiber", "100 um,150 um", "--json",
            "--out", "target/py-compare")
    got = smasim.compare(diameter=6e-3, length=0.013, stroke="3 mm", force=2.0, flow_speed=2,
                         fiber=["100 um", 150e-6])
    want = json.loads(p.stdout)
    assert got == want
    assert want["required_force_N"] == 2.0
    with pytest.raises(smasim.InputError, match="fiber"):
        smasim.compare(diameter="6 mm", length="13 mm", stroke="3 mm", fiber=["100 um", 1e-4])


def _digits(text: str) -> str:
    """The significant digits of a decimal numeral."""
    mant = text.lstrip("-").split("e")[0].replace(".", "")
    return mant.strip("0") or "0"


def test_format_f64_is_shortest_and_round_trips():
    """The CSV number format (the library's): it reads back to the same float, with as many
    significant digits as Python's repr (the shortest round-trip form), positional for
    1e-4 <= |v| < 1e15 and in exponent form otherwise."""
    rng = random.Random(12)
    values = [0.0, 1.0, -2.5, 1e-4, 9.99e-5, 1e15, 9.999e14, 1.5e-9, 200e6, 1e300, 5e-324,
              0.1 + 0.2, 123456789.125, -1e-7, 3e22]
    for _ in range(5000):
        values.append(rng.uniform(-1, 1) * 10 ** rng.uniform(-30, 30))
        values.append(rng.randint(-2**53, 2**53) / 2 ** rng.randint(0, 60))
    values.append(-259795982536565.125)
    for v in values:
        text = smasim.format_f64(v)
        assert float(text) == v, (v, text)
        if v != 0:
            assert len(_digits(text)) == len(_digits(repr(v))), (v, text)
            assert ("e" in text) == (not 1e-4 <= abs(v) < 1e15), (v, text)
    assert smasim.format_f64(-0.0) == "-0"


def test_closed_loop_equals_cli(cli, root, tmp_path):
    """A configuration with [control] runs the closed loop in Python as `smasim simulate` does: the
    same trace (with setpoint, measured and command) and the same tracking figures."""
    path = root / "examples" / "wire-pwm-pid.toml"
    cli("simulate", path, "--no-plots", "--out", tmp_path)
    res = smasim.load(path).simulate()
    assert res.columns[-3:] == ["setpoint", "measured", "command"]
    assert res.to_csv() == (tmp_path / "trace.csv").read_text()
    cli_summary = json.loads((tmp_path / "summary.json").read_text())
    for k in ("tracking_rms_error", "tracking_max_error", "overshoot", "settling_time_s",
              "steady_state_error", "energy_J", "peak_temperature_C"):
        assert res.summary[k] == cli_summary[k], k
    assert res.summary["control"]["kind"] == cli_summary["control"]["kind"] == "pid"
