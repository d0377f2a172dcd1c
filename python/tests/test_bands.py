"""`Scenario.with_fit(...).bands(...)`: prediction bands from a fitted covariance, equal to the
command line's `simulate --with FIT --samples N --seed S`, and against the normal quantiles where
the response is linear in the drawn key."""

import json
import pickle

import numpy as np
import pytest

import smasim

ISOBARIC = ["data/fit/isobaric-50MPa.csv", "data/fit/isobaric-100MPa.txt", "data/fit/isobaric-200MPa.csv"]


def test_bands_equal_the_cli(cli, root, tmp_path, monkeypatch):
    monkeypatch.chdir(root)
    fit = smasim.fit_isobaric(ISOBARIC, starts=1)
    frag = tmp_path / "fitted.toml"
    fit.write(frag)
    out = tmp_path / "sim"
    p = cli("simulate", "examples/flexinol-weight.toml", "--with", frag, "--samples", 30, "--seed", 4,
            "--json", "--no-plots", "--out", out)
    band = json.loads(p.stdout)["band"]
    sc = smasim.load("examples/flexinol-weight.toml").with_fit(fit)
    b = sc.bands(30, seed=4)
    assert b.samples == band["samples"] and b.rejected == band["rejected"]
    assert b.keys == band["keys"] and list(b.quantiles) == band["quantiles"]
    assert {k: list(v) for k, v in b.figures.items()} == band["figures"]
    assert b.to_csv() == (out / "bands.csv").read_text()
    # the same from the fragment file, and the views
    assert smasim.load("examples/flexinol-weight.toml").with_fit(frag).bands(30, seed=4).to_csv() == b.to_csv()
    df = b.to_pandas()
    assert list(df.columns) == b.columns and len(df) == len(b)
    assert set(b.figures_to_pandas()["figure"]) == set(b.figures)
    lo, hi = b.band("stroke_m")
    assert np.all(lo <= hi)
    assert pickle.loads(pickle.dumps(b)).to_csv() == b.to_csv()
    # the fragment survives pickling of the scenario
    assert pickle.loads(pickle.dumps(sc)).bands(30, seed=4).to_csv() == b.to_csv()


def test_band_of_a_linear_response_is_the_normal_quantile(root, monkeypatch):
    # Under a dead weight, at a fixed current, the wire's temperature and strain do not depend on
    # its length, so the stroke is exactly proportional to it: with L ~ N(L0, s²) the 5 % and 95 %
    # quantiles of the peak stroke are x0 (1 ∓ 1.645 s / L0) (z(0.95) = 1.6449).
    monkeypatch.chdir(root)
    L0, s = 0.1, 0.004
    sc = smasim.load(
        "examples/flexinol-weight.toml",
        set={"load.kind": "force", "load.force": "2 N", "simulation.duration": "1.5 s", "drive.count": 1},
    )
    frag = f"""
[fit]
command = "isobaric"
keys = ["actuator.length"]
residual_rms = 0.0

[fit.covariance]
"actuator.length" = [{s * s!r}]
"""
    n = 200
    b = sc.with_fit(frag).bands(n, seed=11)
    x0 = sc.simulate().summary["max_stroke_m"]
    assert b.samples == n and b.rejected == 0
    lo, hi = b.figures["max_stroke_m"]
    # a sample quantile's standard error: sqrt(p (1 - p) / n) / φ(z) = 0.106 s for n = 200
    tol = 0.5 * s * x0 / L0
    assert lo == pytest.approx(x0 * (1 - 1.6449 * s / L0), abs=tol)
    assert hi == pytest.approx(x0 * (1 + 1.6449 * s / L0), abs=tol)


def test_bands_refuse_what_they_cannot_draw(root, monkeypatch):
    monkeypatch.chdir(root)
    sc = smasim.load("examples/flexinol-weight.toml")
    with pytest.raises(smasim.InputError, match="covariance"):
        sc.bands(10)
    with pytest.raises(smasim.InputError, match="samples"):
        sc.bands(1)
    with pytest.raises(smasim.InputError, match="at most 100000"):
        sc.bands(100001)
    with pytest.raises(smasim.ConfigError):
        sc.with_fit("missing-fragment.toml")
