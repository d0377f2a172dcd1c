"""The scripts in examples/python run (small sizes)."""

import subprocess
import sys

import pytest


def test_monte_carlo_small(root, monkeypatch):
    monkeypatch.syspath_prepend(str(root / "examples" / "python"))
    import monte_carlo

    jobs = monte_carlo.draw(8, seed=3)
    assert jobs == monte_carlo.draw(8, seed=3)
    rows = [monte_carlo.run_one(j) for j in jobs]
    ok = [r for r in rows if "error" not in r]
    assert len(ok) == 8
    assert all(0.5 < r["max_stroke_mm"] < 3 for r in ok)
    p = subprocess.run([sys.executable, str(root / "examples/python/monte_carlo.py"), "--runs", "40",
                        "--workers", "2", "--threads"], capture_output=True, text=True, check=True)
    assert "40 of 40 runs succeeded" in p.stdout


def test_controller_script(root):
    p = subprocess.run([sys.executable, str(root / "examples/python/controller.py")],
                       capture_output=True, text=True, check=True)
    assert "stroke after 0.5 s" in p.stdout


def test_fig7_and_pulse_script(root, tmp_path):
    pytest.importorskip("matplotlib")
    subprocess.run([sys.executable, str(root / "examples/python/fig7_and_pulse.py"), "--out", str(tmp_path)],
                   capture_output=True, text=True, check=True)
    assert (tmp_path / "fig7.png").stat().st_size > 1000
    assert (tmp_path / "pulse.png").stat().st_size > 1000
