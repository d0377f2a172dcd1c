"""Scenarios and results survive pickling (for concurrent.futures, Dask, Ray)."""

import pickle
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import smasim


def test_scenario_round_trip_keeps_config_and_sets(root):
    for sc in (smasim.example("prototype", set={"actuator.notches": 8}),
               smasim.load(root / "examples" / "fig2-fibre.toml"),
               smasim.load(smasim.example("fig2-fibre").text)):
        back = pickle.loads(pickle.dumps(sc))
        assert isinstance(back, smasim.Scenario)
        assert back.name == sc.name and back.sets == sc.sets and back.text == sc.text
        assert back.check() == sc.check()


def test_result_round_trip_is_plain_data():
    r = smasim.example("prototype").simulate()
    back = pickle.loads(pickle.dumps(r))
    assert back.columns == r.columns and back.summary == r.summary and back.name == r.name
    for k in r.trace:
        assert np.array_equal(back.trace[k], r.trace[k])
    assert back.to_csv() == r.to_csv()


def test_simulation_in_progress_does_not_pickle():
    with pytest.raises(TypeError):
        pickle.dumps(smasim.example("prototype").simulation())


def _run(sc):
    return sc.simulate()


def test_process_pool_fan_out():
    scs = [smasim.example("prototype", set={"drive.current": f"{5 + 0.5 * k} A"}) for k in range(3)]
    with ProcessPoolExecutor(2) as ex:
        par = list(ex.map(_run, scs))
    for p, sc in zip(par, scs):
        assert p.to_csv() == sc.simulate().to_csv()
