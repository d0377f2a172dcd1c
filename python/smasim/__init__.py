"""smasim: simulate and design shape memory alloy (NiTi) tension actuators, after Lu, Grant &
Hayward, "Design and comparison of high strain shape memory alloy actuators", ICRA 1997.

The Python face of the ``smasim`` command line, with the same names::

    import smasim
    sc = smasim.example("prototype")            # or smasim.load("my.toml", set={"actuator.disks": 12})
    rep = sc.check()                            # smasim check: a dict
    res = sc.simulate()                         # smasim simulate: res.trace (NumPy), res.summary (dict)
    res.trace["stroke_m"].max(), res.summary["rise_time_s"]
    smasim.curves(sc), smasim.sweep(sc, "actuator.disks=6..12:7", ["max_force"])
    smasim.design(force="2 N", stroke="3 mm", diameter="6 mm", length="13 mm")
    smasim.compare(diameter="6 mm", length="13 mm", stroke="3 mm")

    sim = sc.simulation()                       # the stepping simulation, for a Python controller
    while sim.time < sim.duration:
        s = sim.sample()
        sim.set_current(0.3 if s["temperature_C"] < 80 else 0.0)
        sim.advance_to(sim.time + 1e-3)
    res = sim.finish()

Numbers are SI (m, N, A, s, K, Pa); strings carry units as in the configuration files ("100 um",
"20 degC", "4 bar"). Errors are :class:`ConfigError` (with ``file``, ``line``, ``key``,
``message``), :class:`InputError` and :class:`RunError`, all :class:`SmasimError`. Every run
releases the GIL, and scenarios and results pickle, so runs fan out over threads, processes
(``concurrent.futures``), Dask or Ray.
"""

from __future__ import annotations

import math
import os
import warnings as _warnings
from pathlib import Path
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union, cast

import numpy as np

from . import _smasim
from ._smasim import ConfigError, InputError, RunError, SmasimError

__version__: str = _smasim.__version__

__all__ = [
    "ConfigError",
    "SmasimWarning",
    "InputError",
    "RunError",
    "SmasimError",
    "Bands",
    "Curves",
    "Designs",
    "Fit",
    "Result",
    "Scenario",
    "Simulation",
    "SweepResult",
    "check",
    "compare",
    "curves",
    "design",
    "design_material",
    "example",
    "examples",
    "fit_isobaric",
    "fit_response",
    "fit_thermal",
    "format_f64",
    "load",
    "simulate",
    "sweep",
]

class SmasimWarning(UserWarning):
    """A warning of smasim's (a run past the wire's rating, a drive that overheats, a key the data
    cannot identify, ...): raised through :mod:`warnings` and kept in the result's ``warnings``."""


def __dir__() -> List[str]:
    # the public names only: the module's imports (np, os, math, ...) are not part of the API
    return sorted(__all__ + ["__version__"])


def _warn(messages: Iterable[str]) -> None:
    for m in messages:
        _warnings.warn(m, SmasimWarning, stacklevel=3)


Number = Union[int, float]
Quantity = Union[int, float, str]
Sets = Union[Mapping[str, Any], Sequence[str], None]


# ----------------------------------------------------------------------------------------------
# helpers


def _set_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, (list, tuple)):
        import json

        # a JSON array of numbers, strings and booleans is a TOML inline array
        return json.dumps(list(v), default=_json_default)
    return str(v)


def _set_list(set: Sets) -> List[str]:
    """`set=` as the command line's `--set KEY=VALUE` strings, in order."""
    if set is None:
        return []
    if isinstance(set, str):
        return [set]
    if isinstance(set, Mapping):
        return [f"{k}={_set_value(v)}" for k, v in set.items()]
    out = []
    for s in set:
        if not isinstance(s, str):
            raise TypeError(f"set: expected a dict or KEY=VALUE strings, found {s!r}")
        out.append(s)
    return out


def _is_path(source: Any) -> bool:
    """A path, not TOML text: a PathLike, or a one-line string without `=`."""
    return isinstance(source, os.PathLike) or (isinstance(source, str) and "\n" not in source and "=" not in source)


def _read_text(path: Path, what: str) -> str:
    """A file's text as the command line reads it: a regular file of at most 16 MB (not a FIFO or a
    device); ConfigError naming the file otherwise."""
    text, why = _smasim.read_input(str(path))
    if text is None:
        message = f"cannot read the {what}: {why}"
        err = ConfigError(f"{path}: {message}")
        err.file, err.line, err.key, err.message = str(path), None, None, message
        raise err
    return text


def _json_default(v: Any) -> Any:
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.floating):
        return float(v)
    if isinstance(v, np.ndarray):
        return v.tolist()
    raise TypeError(f"cannot write {type(v).__name__} {v!r} as a configuration value")


def _toml_dumps(d: Mapping[str, Any]) -> str:
    """A nested dict as TOML text (tables for dicts, arrays for lists), written by the library."""
    import json

    try:
        text = json.dumps(d, default=_json_default, allow_nan=False)
    except ValueError:
        raise InputError("the configuration dict holds a NaN or an infinity, which no key takes") from None
    return _smasim.toml_text(text)


def _si(value: Quantity, dim: str, name: str) -> float:
    """A number (SI) or a string with a unit, as an SI float."""
    if isinstance(value, bool):
        raise TypeError(f"{name}: expected a number or a quantity string, found {value!r}")
    if isinstance(value, (int, float, np.integer, np.floating)):
        return float(value)
    if isinstance(value, str):
        try:
            return _smasim.parse_quantity(value, dim)
        except InputError as e:
            raise InputError(f"{name} {e}") from None
    raise TypeError(f"{name}: expected a number or a quantity string, found {value!r}")


def format_f64(v: float) -> str:
    """A number as the command line's CSV files write it: the shortest digits that read back to the
    same float, positional for 1e-4 <= |v| < 1e15 and in exponent form (``1.5e-9``) otherwise."""
    return _smasim.format_f64(float(v))


def _csv_text(columns: List[str], data: Mapping[str, np.ndarray]) -> str:
    """The text of a CSV file of the command line's (trace.csv, bands.csv) from named columns."""
    n = len(data[columns[0]]) if columns else 0
    table = np.column_stack([np.asarray(data[c], dtype="<f8") for c in columns]) if n else np.zeros((0, len(columns)))
    return _smasim.csv_text(list(columns), n, np.ascontiguousarray(table, dtype="<f8").tobytes())


# ----------------------------------------------------------------------------------------------
# results


def _pandas(what: str) -> Any:
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(f"{what}.to_pandas needs pandas: pip install pandas") from e
    return pd


class SweepResult(dict):  # type: ignore[type-arg]
    """sweep.csv's columns as a dict of NumPy arrays (and ``error``); ``to_pandas()`` gives the table."""

    def to_pandas(self) -> Any:
        return _pandas("sweep").DataFrame(dict(self))


class Curves(list):  # type: ignore[type-arg]
    """One dict a curve (see :func:`curves`); ``to_pandas()`` gives curves.csv's long table."""

    def to_pandas(self) -> Any:
        pd = _pandas("curves")
        frames = []
        for c in self:
            n = len(c["force_N"])
            cols = {k: v for k, v in c.items() if isinstance(v, np.ndarray)}
            head = {k: [c[k]] * n for k in ("curve", "curve_fraction", "curve_temperature_C")}
            frames.append(pd.DataFrame({**head, **cols}))
        return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


class Designs(dict):  # type: ignore[type-arg]
    """designs.json as a dict; ``to_pandas()`` gives one row a design, ``scenario(k)`` the k-th
    design's configuration (designs/NN.toml) as a :class:`Scenario`."""

    _configs: List[str] = []

    def to_pandas(self) -> Any:
        return _pandas("design").DataFrame(self.get("designs", []))

    def scenario(self, k: int) -> "Scenario":
        if not 0 <= k < len(self._configs):
            raise IndexError(f"design {k}: the search reported {len(self._configs)}")
        return Scenario((f"designs/{k + 1:02}.toml", self._configs[k], None, [], f"design-{k + 1:02}"))


class Result:
    """A simulation's result, as plain data (it pickles).

    Attributes:
        name: the scenario's name.
        trace: the trace, a dict of NumPy arrays named as trace.csv's columns (``time_s``,
            ``current_A``, ``voltage_V``, ``power_W``, ``temperature_C``, ``martensite_fraction``,
            ``stress_Pa``, ``strain``, ``force_N``, ``length_m``, ``stroke_m``, ``resistance_ohm``,
            ``energy_J``, ``heat_lost_J``, ``temperature_max_C`` (the hottest point; a clamped wire's
            centre), and with an antagonist ``antagonist_temperature_C``,
            ``antagonist_martensite_fraction``, ``antagonist_stress_Pa``).
        summary: summary.json as a dict (``peak_temperature_C``, ``max_stroke_m``, ``rise_time_s``,
            ``fall_time_s`` (None when not reached), ``peak_force_N``, ``energy_J``, ..., ``name``,
            ``samples``, ``warnings``).
    """

    __slots__ = ("name", "columns", "trace", "summary")

    def __init__(self, name: str, columns: List[str], trace: Dict[str, np.ndarray], summary: Dict[str, Any]):
        self.name = name
        self.columns = list(columns)
        self.trace = trace
        self.summary = summary

    @classmethod
    def _from_native(cls, name: str, data: Tuple[List[str], int, bytes, str]) -> "Result":
        import json

        header, rows, raw, summary = data
        table = np.frombuffer(raw, dtype="<f8").reshape(rows, len(header))
        trace = {h: np.ascontiguousarray(table[:, j]) for j, h in enumerate(header)}
        return cls(name, header, trace, json.loads(summary))

    def __getstate__(self) -> Dict[str, Any]:
        return {"name": self.name, "columns": self.columns, "trace": self.trace, "summary": self.summary}

    def __setstate__(self, state: Dict[str, Any]) -> None:
        for k in self.__slots__:
            setattr(self, k, state[k])

    def __len__(self) -> int:
        return len(self.trace[self.columns[0]]) if self.columns else 0

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"<smasim.Result {self.name!r}: {len(self)} samples, peak {s.get('peak_temperature_C', float('nan')):.2f} °C, "
            f"max stroke {1e3 * s.get('max_stroke_m', float('nan')):.4f} mm>"
        )

    def to_pandas(self) -> "Any":
        """The trace as a pandas DataFrame (needs pandas)."""
        return _pandas("Result").DataFrame({c: self.trace[c] for c in self.columns})

    #: the panels of :meth:`plot`: (column, scale, axis label)
    PANELS = (
        ("temperature_C", 1.0, "temperature (°C)"),
        ("martensite_fraction", 1.0, "martensite fraction"),
        ("stroke_m", 1e3, "stroke (mm)"),
        ("force_N", 1.0, "force (N)"),
        ("resistance_ohm", 1.0, "resistance (Ω)"),
    )

    def plot(self, columns: Optional[Sequence[str]] = None) -> Any:
        """The response against time, one panel a column (default temperature, martensite fraction,
        stroke, force and resistance; needs matplotlib); returns the figure."""
        try:
            import matplotlib.pyplot as plt
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Result.plot needs matplotlib: pip install matplotlib") from e
        panels = [p for p in self.PANELS if columns is None or p[0] in columns]
        panels += [(c, 1.0, c) for c in (columns or []) if c not in [p[0] for p in panels]]
        fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(6, 1.6 * len(panels) + 0.6), squeeze=False)
        t = self.trace["time_s"]
        for ax, (c, scale, label) in zip(axes[:, 0], panels):
            ax.plot(t, scale * self.trace[c])
            ax.set_ylabel(label, fontsize="small")
        axes[-1, 0].set_xlabel("time (s)")
        fig.suptitle(self.name)
        return fig

    def _repr_html_(self) -> str:
        """A notebook's view: the summary's figures as a table."""
        import html

        rows = "".join(
            f"<tr><td>{html.escape(str(k))}</td><td>{html.escape(str(v))}</td></tr>"
            for k, v in self.summary.items()
            if k not in ("warnings", "name")
        )
        warn = "".join(f"<li>{html.escape(w)}</li>" for w in self.summary.get("warnings", []))
        return (
            f"<div><b>{html.escape(self.name)}</b>: {len(self)} samples<table>{rows}</table>"
            + (f"<ul>{warn}</ul>" if warn else "")
            + "</div>"
        )

    def to_csv(self, path: Union[str, os.PathLike, None] = None) -> str:
        """The trace as the text of trace.csv (the same header and digits); written to `path` if given."""
        text = _csv_text(self.columns, self.trace)
        if path is not None:
            Path(path).write_text(text)
        return text


class Bands:
    """Prediction bands (``smasim simulate --samples N --seed S``): parameter sets drawn from the
    covariance of fitted keys, each simulated, and the 5 % and 95 % quantiles, as plain data (it
    pickles).

    Attributes:
        name: the scenario's name.
        columns: bands.csv's header: ``time_s``, then ``<column>_p05`` and ``<column>_p95`` for
            every trace column.
        data: those columns as a dict of NumPy arrays.
        figures: summary.json's ``band["figures"]``: figure name → (p05, p95), in the summary's SI
            units (``max_stroke_m``, ``peak_temperature_C``, ...).
        samples, rejected: the drawn sets that simulated, and those the configuration refused.
        keys: the fitted keys drawn.
        quantiles: (0.05, 0.95).
    """

    __slots__ = ("name", "columns", "data", "figures", "samples", "rejected", "keys", "quantiles")

    def __init__(self, name: str, data: Tuple[List[str], int, bytes, str]):
        import json

        header, rows, raw, band = data
        table = np.frombuffer(raw, dtype="<f8").reshape(rows, len(header))
        self.name = name
        self.columns: List[str] = list(header)
        self.data: Dict[str, np.ndarray] = {h: np.ascontiguousarray(table[:, j]) for j, h in enumerate(header)}
        b = json.loads(band)
        self.figures: Dict[str, Tuple[float, float]] = {k: (v[0], v[1]) for k, v in b["figures"].items()}
        self.samples: int = b["samples"]
        self.rejected: int = b["rejected"]
        self.keys: List[str] = list(b["keys"])
        self.quantiles: Tuple[float, float] = (b["quantiles"][0], b["quantiles"][1])

    def __getstate__(self) -> Dict[str, Any]:
        return {k: getattr(self, k) for k in self.__slots__}

    def __setstate__(self, state: Dict[str, Any]) -> None:
        for k in self.__slots__:
            setattr(self, k, state[k])

    def __len__(self) -> int:
        return len(self.data["time_s"])

    def __repr__(self) -> str:
        return f"<smasim.Bands {self.name!r}: {self.samples} samples ({self.rejected} rejected) over {', '.join(self.keys)}>"

    def band(self, column: str) -> Tuple[np.ndarray, np.ndarray]:
        """The (p05, p95) arrays of one trace column, e.g. ``bands.band("stroke_m")``."""
        lo, hi = f"{column}_p05", f"{column}_p95"
        if lo not in self.data:
            names = sorted({c[:-4] for c in self.columns if c.endswith("_p05")})
            raise KeyError(f"{column!r}: the bands have {', '.join(names)}")
        return self.data[lo], self.data[hi]

    def to_pandas(self) -> Any:
        """bands.csv as a pandas DataFrame (needs pandas)."""
        return _pandas("Bands").DataFrame({c: self.data[c] for c in self.columns})

    def figures_to_pandas(self) -> Any:
        """The summary figures' bands, one row a figure (``figure``, ``p05``, ``p95``)."""
        return _pandas("Bands").DataFrame(
            {
                "figure": list(self.figures),
                "p05": [v[0] for v in self.figures.values()],
                "p95": [v[1] for v in self.figures.values()],
            }
        )

    def to_csv(self, path: Union[str, os.PathLike, None] = None) -> str:
        """The text of bands.csv (the same header and digits); written to `path` if given."""
        text = _csv_text(self.columns, self.data)
        if path is not None:
            Path(path).write_text(text)
        return text

    def plot(self, result: Optional["Result"] = None, columns: Optional[Sequence[str]] = None) -> Any:
        """The bands against time, one panel a column (default as :meth:`Result.plot`), with the
        nominal `result` drawn over them if given (needs matplotlib); returns the figure."""
        try:
            import matplotlib.pyplot as plt
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Bands.plot needs matplotlib: pip install matplotlib") from e
        panels = [p for p in Result.PANELS if columns is None or p[0] in columns]
        fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(6, 1.6 * len(panels) + 0.6), squeeze=False)
        t = self.data["time_s"]
        for ax, (c, scale, label) in zip(axes[:, 0], panels):
            lo, hi = self.band(c)
            ax.fill_between(t, scale * lo, scale * hi, alpha=0.3, label="5–95 %")
            if result is not None:
                ax.plot(result.trace["time_s"], scale * result.trace[c], label="nominal")
            ax.set_ylabel(label, fontsize="small")
        axes[0, 0].legend(fontsize="small")
        axes[-1, 0].set_xlabel("time (s)")
        fig.suptitle(f"{self.name}: {self.samples} samples")
        return fig



# ----------------------------------------------------------------------------------------------
# scenarios


class Scenario:
    """A validated scenario: built from a configuration (file, TOML text, dict or embedded example)
    with `set` overrides, as ``smasim CMD CONFIG --set KEY=VALUE`` builds it.

    It pickles as its configuration text and overrides, and is built again on unpickling.
    """

    __slots__ = ("_native", "_source")

    def __init__(self, source: Tuple[Any, ...]):
        name, text, base_dir, sets, scenario_name = source[:5]
        fragments = [tuple(f) for f in source[5]] if len(source) > 5 else []
        self._source = (name, text, base_dir, list(sets), scenario_name, fragments)
        self._native = _smasim.build(name, text, base_dir, list(sets), scenario_name, fragments)

    def __reduce__(self):
        return (Scenario, (self._source,))

    def __repr__(self) -> str:
        sets = self._source[3]
        return f"<smasim.Scenario {self.name!r}" + (f" set={sets!r}" if sets else "") + ">"

    @property
    def name(self) -> str:
        """The scenario's name (the file's stem, the example's name or ``scenario``)."""
        return self._native.name

    @property
    def warnings(self) -> List[str]:
        """The configuration layer's warnings."""
        return self._native.warnings

    @property
    def duration(self) -> float:
        """The simulated duration (``simulation.duration``), s."""
        return self._native.duration

    @property
    def antagonist(self) -> bool:
        """Whether the load is an antagonist (and the trace has its columns)."""
        return self._native.antagonist

    @property
    def text(self) -> str:
        """The configuration's TOML text (before the overrides)."""
        return self._source[1]

    @property
    def sets(self) -> List[str]:
        """The overrides, as ``KEY=VALUE`` strings."""
        return list(self._source[3])

    def get(self, key: str) -> Optional[float]:
        """A numeric configuration value in SI, or None if the key is not set."""
        return self._native.get_number(key)

    def with_set(self, set: Sets = None, **kwargs: Any) -> "Scenario":
        """A new scenario with more overrides: ``sc.with_set({"actuator.disks": 12})``."""
        extra = _set_list(set) + _set_list(kwargs or None)
        name, text, base_dir, sets, scenario_name, fragments = self._source
        return Scenario((name, text, base_dir, sets + extra, scenario_name, fragments))

    def with_fit(self, fit: Union["Fit", str, os.PathLike]) -> "Scenario":
        """A new scenario with a fitted fragment merged in, as ``--with FILE`` merges it (before
        the overrides): a :class:`Fit`, the path of a fragment ``fit --write`` wrote, or its text.
        The last fragment with a ``[fit.covariance]`` table is the one :meth:`bands` draws from."""
        if isinstance(fit, Fit):
            frag = ("<fit>", fit.fragment)
        elif _is_path(fit):
            path = Path(os.fspath(fit))
            frag = (str(path), _read_text(path, "configuration fragment"))
        elif isinstance(fit, str):
            frag = ("<fragment>", fit)
        else:
            raise TypeError(f"with_fit: expected a Fit, a path or fragment text, found {type(fit).__name__}")
        name, text, base_dir, sets, scenario_name, fragments = self._source
        return Scenario((name, text, base_dir, sets, scenario_name, fragments + [frag]))

    def bands(self, samples: int = 200, seed: int = 1) -> Bands:
        """``smasim simulate --with FIT --samples N --seed S``: prediction bands from the covariance
        of the fitted keys (see :meth:`with_fit`), drawn and simulated in parallel (GIL released).
        Raises InputError without a covariance, or for fewer than 2 samples."""
        if not isinstance(samples, int) or isinstance(samples, bool) or samples < 0:
            raise InputError(f"bands: samples must be a whole number, found {samples!r}")
        if not isinstance(seed, int) or isinstance(seed, bool) or not 0 <= seed < 2**64:
            raise InputError(f"bands: seed must be an integer in 0..2**64, found {seed!r}")
        return Bands(self.name, self._native.bands(samples, seed))

    def check(self) -> Dict[str, Any]:
        """``smasim check --json``: derived quantities (fibre count and lengths, gain, resistance,
        thermal constants, stresses and pulls, ...), warnings and, with ``[control]``, the loop's
        description under ``"control"``, as a dict."""
        import json

        rep = json.loads(self._native.check())
        _warn(rep.get("warnings", []))
        return rep

    def simulate(self) -> Result:
        """``smasim simulate``: the response to the drive (GIL released). Raises RunError; the
        run's warnings are raised as :class:`SmasimWarning` and kept in ``summary["warnings"]``."""
        res = Result._from_native(self.name, self._native.simulate())
        _warn(res.summary.get("warnings", []))
        return res

    def summary(self) -> Dict[str, Any]:
        """The run's summary alone (no trace is copied into Python): the figures of summary.json
        without ``name``, ``samples`` and ``warnings``. For Monte Carlo runs."""
        import json

        return json.loads(self._native.simulate_summary())

    def simulation(self) -> "Simulation":
        """The stepping simulation of this scenario."""
        return Simulation(self)

    def curves(self, fractions=None, temperatures=None, extension=None) -> List[Dict[str, Any]]:
        """``smasim curves``: see :func:`smasim.curves`."""
        return curves(self, fractions=fractions, temperatures=temperatures, extension=extension)

    def sweep(self, vary, metric, stroke=None) -> Dict[str, Any]:
        """``smasim sweep``: see :func:`smasim.sweep`."""
        return sweep(self, vary, metric, stroke=stroke)


def load(source: Union[str, os.PathLike, Mapping[str, Any]], set: Sets = None) -> Scenario:
    """Loads a scenario, as ``smasim CMD CONFIG --set ...``.

    Args:
        source: a path to a TOML file (``str`` or ``pathlib.Path``), TOML text (a ``str`` with a
            newline or ``=`` in it), or a dict of the configuration's tables
            (``{"actuator": {"disks": 8, ...}, ...}``).
        set: overrides, a dict ``{"actuator.disks": 12, "drive.current": "0.4 A"}`` or
            ``KEY=VALUE`` strings, applied in order.

    Raises:
        ConfigError: with ``file``, ``line``, ``key`` and ``message``.
    """
    sets = _set_list(set)
    if isinstance(source, Mapping):
        return Scenario(("<dict>", _toml_dumps(source), None, sets, "scenario"))
    if _is_path(source):
        path = Path(os.fspath(source))
        text = _read_text(path, "configuration file")
        return Scenario((str(path), text, str(path.parent), sets, path.stem or "scenario"))
    if isinstance(source, str):
        return Scenario(("<string>", source, None, sets, "scenario"))
    raise TypeError(f"load: expected a path, TOML text or a dict, found {type(source).__name__}")


def example(name: str, set: Sets = None) -> Scenario:
    """An embedded example (``smasim --example NAME``), e.g. ``"prototype"``; see :func:`examples`."""
    text = _smasim.example_text(name)
    return Scenario((f"{name}.toml", text, None, _set_list(set), name))


def examples() -> Dict[str, str]:
    """The embedded examples: name → description (``smasim examples``)."""
    return dict(_smasim.examples())


def check(scenario: Scenario) -> Dict[str, Any]:
    """``smasim check``: :meth:`Scenario.check`."""
    return scenario.check()


def simulate(scenario: Scenario) -> Result:
    """``smasim simulate``: :meth:`Scenario.simulate`."""
    return scenario.simulate()


# ----------------------------------------------------------------------------------------------
# the stepping simulation


class Simulation:
    """A simulation advanced step by step, for a controller written in Python::

        sim = smasim.example("prototype").simulation()
        sim.set_current(0.25)           # A at the terminals, from now on
        sim.advance_to(0.2)             # s; every instant advanced to is a breakpoint
        sim.sample()["temperature_C"]
        res = sim.finish()              # a Result, as simulate() gives for the same inputs

    Not picklable (it is a run in progress); pickle its scenario instead.
    """

    __slots__ = ("_native", "_name", "_columns")

    def __init__(self, scenario: Scenario):
        self._native = scenario._native.simulation()
        self._name = scenario.name
        self._columns = _smasim.trace_header(scenario.antagonist)

    def __reduce__(self):
        raise TypeError("a smasim.Simulation in progress cannot be pickled; pickle its Scenario")

    @property
    def time(self) -> float:
        """The simulated time reached, s."""
        return self._native.time

    @property
    def duration(self) -> float:
        """The end of the run, s."""
        return self._native.duration

    def advance_to(self, t: float) -> float:
        """Advances to `t` s (at most the duration); returns the time reached. GIL released."""
        return self._native.advance_to(float(t))

    def set_current(self, current: float, unit: int = 0) -> None:
        """Holds a constant terminal current (A) on `unit` (0 the actuator, 1 the antagonist) from
        now on; with a voltage or power supply, the constant voltage or power."""
        self._native.set_current(float(current), int(unit))

    def sample(self) -> Dict[str, float]:
        """The present instant as a dict of the trace's columns."""
        return dict(zip(self._columns, self._native.sample()))

    def finish(self) -> Result:
        """Ends the run where it is: the trace and summary (the simulation cannot be used after)."""
        res = Result._from_native(self._name, self._native.finish())
        _warn(res.summary.get("warnings", []))
        return res


# ----------------------------------------------------------------------------------------------
# curves, sweep, design, compare


def _value_texts(values: Sequence[Any], unit: str, name: str) -> str:
    """A list of curve values as the command's comma-separated option: numbers in `unit`."""
    if isinstance(values, (str, bytes)) or not isinstance(values, Sequence):
        raise TypeError(f"`{name}` takes a list, not {type(values).__name__}")
    return ",".join(_value_text(v, unit, name) for v in values)


def _value_text(v: Any, unit: str, name: str) -> str:
    """One value as the option takes it: a string as given (with its unit), a number in `unit`."""
    if isinstance(v, str):
        return v
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise TypeError(f"`{name}` takes numbers or strings with units, not {type(v).__name__}")
    if not math.isfinite(float(v)):
        raise InputError(f"`{name}` = {v}: expected a finite value")
    return f"{float(v)!r} {unit}".strip()


def _length_text(v: Optional[Quantity], name: str) -> Optional[str]:
    """A length as its option takes it: a string as given, a number in m."""
    return None if v is None else _value_text(v, "m", name)


def _extension(extension: Union[str, Tuple[Quantity, Quantity, int], None]) -> Optional[str]:
    """The extension as ``--extension`` takes it: ``"A..B:N"``, numbers in m."""
    if extension is None or isinstance(extension, str):
        return extension
    a, b, n = extension
    return f"{_value_text(a, 'm', 'extension')}..{_value_text(b, 'm', 'extension')}:{int(n)}"


def curves(
    scenario: Scenario,
    fractions: Optional[Sequence[float]] = None,
    temperatures: Optional[Sequence[Quantity]] = None,
    extension: Union[str, Tuple[Quantity, Quantity, int], None] = None,
) -> "Curves":
    """``smasim curves``: force against displacement at fixed martensite fractions (default 0, 0.25,
    0.5, 0.75, 1) or temperatures (LGH97 Figs. 7, 10, 11).

    Args:
        fractions: martensite fractions in [0, 1].
        temperatures: instead of fractions: K as numbers or strings with units (``"75 degC"``);
            ξ on the heating branch.
        extension: from the memorized length: ``"0 mm..3 mm:61"`` or ``(a, b, n)``; default 0 to
            1.5 × the rest extension, 61 points (with the rest extension itself).

    Returns:
        one dict per curve, with curves.csv's columns: ``curve`` (its label), ``curve_fraction``
        and ``curve_temperature_C`` (None for the other family), and NumPy arrays
        ``martensite_fraction``, ``displacement_m``, ``force_N``, ``strain``, ``stress_Pa``.
    """
    import json

    fr = None if fractions is None else _value_texts(fractions, "", "fractions")
    te = None if temperatures is None else _value_texts(temperatures, "K", "temperatures")
    data = json.loads(scenario._native.curves(fr, te, _extension(extension)))
    out = []
    for c in data["curves"]:
        pts = c["points"]
        xi, t = c["martensite_fraction"], c.get("temperature_C")
        label = f"ξ = {xi:.2f}" if xi is not None else f"{t:.1f} °C"
        d: Dict[str, Any] = {"curve": label, "curve_fraction": xi, "curve_temperature_C": t}
        for k in ("martensite_fraction", "displacement_m", "force_N", "strain", "stress_Pa"):
            d[k] = np.array([p[k] for p in pts], dtype=float)
        out.append(d)
    return Curves(out)


def sweep(
    scenario: Scenario,
    vary: Union[str, Sequence[str], Mapping[str, Tuple[Any, Any, int]]],
    metric: Union[str, Sequence[str]],
    stroke: Optional[Quantity] = None,
) -> "SweepResult":
    """``smasim sweep``: metrics over a grid of one or two keys, in parallel (GIL released).

    Args:
        vary: ``"actuator.disks=6..12:7"`` (as ``--vary``), a list of one or two such strings, or
            a dict ``{"actuator.disks": (6, 12, 7)}``.
        metric: names, a list or comma-separated (``max_force``, ``rise_time``, ``max_stroke``, ...).
        stroke: the stroke of ``force_at_stroke`` (m or a string with a unit).

    Returns:
        sweep.csv's columns: each varied key and each metric a NumPy array (NaN where a point
        failed), in row-major order (the last key fastest), and ``error`` a list (None or why).
    """
    import json

    if isinstance(vary, str):
        varies = [vary]
    elif isinstance(vary, Mapping):
        varies = []
        for k, spec in vary.items():
            if isinstance(spec, str):
                varies.append(f"{k}={spec}")
            else:
                a, b, n = spec
                varies.append(f"{k}={_set_value(a)}..{_set_value(b)}:{int(n)}")
    else:
        varies = list(vary)
    metrics = [m.strip() for m in metric.split(",")] if isinstance(metric, str) else list(metric)
    data = json.loads(scenario._native.sweep(varies, metrics, _length_text(stroke, "stroke")))
    pts = data["points"]
    out = SweepResult()
    for j, k in enumerate(data["keys"]):
        out[k] = np.array([p["values"][j] for p in pts], dtype=float)
    for j, m in enumerate(data["metrics"]):
        out[m] = np.array([np.nan if p["metrics"][j] is None else p["metrics"][j] for p in pts], dtype=float)
    out["error"] = [p["error"] for p in pts]
    return out


#: the SI unit a plain number means for each design option (the options are the flags' names)
_DESIGN_UNITS = {
    "force": "N", "stroke": "m", "diameter": "m", "length": "m", "clearance": "m",
    "min_notch_pitch": "m", "fiber": "m", "min_fiber": "m", "disk_thickness": "m",
    "current": "A", "max_rise_time": "s", "max_fall_time": "s", "ambient": "K",
    "flow_speed": "m/s", "max_stress": "Pa", "max_strain": "", "max_total_strain": "",
    "max_contraction": "", "frequency": "Hz", "max_length": "m", "max_voltage": "V",
    "max_current": "A", "margin": "",
}


def _option_text(key: str, v: Any) -> str:
    """A design option as the flag takes it: a string as given, a number in the option's SI unit."""
    return _value_text(v, _DESIGN_UNITS.get(key, ""), key)


def design(
    force: Quantity,
    stroke: Quantity,
    diameter: Optional[Quantity] = None,
    length: Optional[Quantity] = None,
    *,
    kind: str = "woven",
    top: int = 10,
    **options: Any,
) -> "Designs":
    """``smasim design [--kind wire]``: woven geometries (LGH97 §4.1, the default) or straight wires
    and bundles that meet the requirements, ranked, each simulated for its speed (GIL released).

    The options are the command's flags with underscores (``--max-strain`` is ``max_strain``,
    ``--flow-speed`` is ``flow_speed``), with the command line's defaults: numbers are SI, strings
    carry units (``force="300 g"``, ``fiber=["100 um", "150 um"]``); ``notches``, ``disks`` and
    ``count`` are ``"A..B"`` or ``(a, b)``, ``angles`` a list of degrees or the flag's text. Woven
    designs need ``diameter`` and ``length``; wires take ``bias`` (weight, spring, antagonist),
    ``frequency``, ``max_length``, ``source``, ... The result equals ``smasim design --json``
    (``python/tests/test_design.py``); a search that finds nothing returns no designs and raises a
    :class:`SmasimWarning` saying why.

    Returns:
        designs.json as a dict (``designs``: the ranked designs with their figures and ``config``;
        and the search's counts); ``to_pandas()`` gives one row a design, and ``scenario(k)`` the
        k-th design (from 0) as a :class:`Scenario`.
    """
    import json

    req: Dict[str, Any] = {"force": _option_text("force", force), "stroke": _option_text("stroke", stroke), "top": int(top)}
    if diameter is not None:
        req["diameter"] = _option_text("diameter", diameter)
    if length is not None:
        req["length"] = _option_text("length", length)
    for k, v in options.items():
        if v is None:
            continue
        if k == "fiber":
            vals = [v] if isinstance(v, (str, int, float)) else list(v)
            req[k] = [_option_text(k, x) for x in vals]
        elif k in ("notches", "disks", "count") and isinstance(v, (tuple, list)):
            a, b = v
            req[k] = f"{int(a)}..{int(b)}"
        elif k == "angles" and not isinstance(v, str):
            req[k] = ",".join(repr(float(a)) for a in v)
        elif k in ("bias", "source", "medium", "material", "objective", "force_at") or k in ("notches", "disks", "count"):
            req[k] = str(v)
        else:
            req[k] = _option_text(k, v)
    text, configs, why = _smasim.design_request(kind, json.dumps(req))
    out = Designs(json.loads(text))
    out._configs = list(configs)
    if why is not None:
        _warn([f"no feasible design: {why}"])
    return out


def design_material(
    scenario: Scenario,
    *,
    cycle_time: Optional[Quantity] = None,
    frequency: Optional[Quantity] = None,
    stroke: Optional[Quantity] = None,
    hold: bool = False,
    ambient: Optional[Quantity] = None,
    range: str = "-40..80",
) -> Dict[str, Any]:
    """``smasim design material CONFIG``: the transformation temperatures the scenario needs for
    one target (``cycle_time`` or ``frequency``, ``stroke``, or ``hold`` the cold state undriven),
    as a shift of all four of its material's, found on simulated runs and checked by one. Numbers
    are SI, strings carry units (``cycle_time="1 s"``); ``range`` is the shifts searched, in K.

    Returns:
        the answer ``--json`` prints (``shift_K``, the four needed temperatures in °C, ``meets``,
        ...) and, under ``"fragment"``, the configuration fragment ``--write`` writes (None when
        the answer misses the target).
    """
    import json

    units = {"cycle_time": "s", "frequency": "Hz", "stroke": "m", "ambient": "K"}
    req: Dict[str, Any] = {"hold": bool(hold), "range": str(range)}
    for k, v in (("cycle_time", cycle_time), ("frequency", frequency), ("stroke", stroke), ("ambient", ambient)):
        if v is not None:
            req[k] = v if isinstance(v, str) else f"{float(v)!r} {units[k]}"
    text, fragment = _smasim.design_material(scenario._native, json.dumps(req))
    out: Dict[str, Any] = json.loads(text)
    out["fragment"] = fragment
    return out


def compare(
    diameter: Quantity,
    length: Quantity,
    stroke: Quantity,
    *,
    force: Optional[Quantity] = None,
    pressure: Quantity = "4 bar",
    current: Optional[Quantity] = None,
    fiber: Union[Quantity, Sequence[Quantity]] = "100 um",
    material: str = "flexinol-lt",
    max_stress: Optional[Quantity] = "172 MPa",
    top: int = 2,
    medium: str = "air",
    flow_speed: Optional[Quantity] = None,
) -> Dict[str, Any]:
    """``smasim compare``: the best SMA designs against a solenoid and a McKibben muscle of the same
    envelope (LGH97 §4.3–4.4), with the command's defaults and checks. Numbers are SI, strings
    carry units; ``max_stress=None`` (or ``"none"``) lifts the stress limit; ``force`` makes the SMA
    designs the lightest that pull it at the stroke; ``flow_speed`` cools them in a cross flow.

    Returns:
        compare.json as a dict: ``actuators``, a list of rows with ``kind``, ``name``,
        ``force_at_stroke_N``, ``max_force_N``, ``stroke_m``, ``mass_kg``, ``rise_time_s``,
        ``work_J``, ``work_per_mass_J_per_kg``, ``power_W`` (and ``meets_force`` with a force),
        and ``required_force_N`` with a force.
    """
    import json

    def text(v: Any, unit: str, name: str) -> str:
        return _value_text(v, unit, name)

    def opt(v: Optional[Quantity], unit: str, name: str) -> Optional[str]:
        return None if v is None else text(v, unit, name)

    fibers = [fiber] if isinstance(fiber, (str, int, float)) else list(fiber)
    report = _smasim.compare(
        text(diameter, "m", "diameter"),
        text(length, "m", "length"),
        text(stroke, "m", "stroke"),
        opt(force, "N", "force"),
        text(pressure, "Pa", "pressure"),
        opt(current, "A", "current"),
        [text(f, "m", "fiber") for f in fibers],
        material,
        "none" if max_stress is None else text(max_stress, "Pa", "max_stress"),
        int(top),
        medium,
        opt(flow_speed, "m/s", "flow_speed"),
    )
    return cast(Dict[str, Any], json.loads(report))


# ----------------------------------------------------------------------------------------------
# fits


class Fit:
    """A finished ``smasim fit``: what ``fit … --json`` prints, as Python data (it pickles).

    Attributes:
        report: fit.json as a dict (``parameters``, ``residual_rms``, ``evaluations``,
            ``correlation``, ``series``, ``warnings``, ...), values in SI.
        values: fitted key → SI value (the per-file strain offsets of an isobaric fit included).
        std_errors: key → standard error (None where the data cannot identify the key).
        intervals: key → (low, high) 95 % interval (None where undefined).
        correlation: the correlation matrix, a NumPy array in the order of ``keys``.
        fragment: the configuration fragment ``--write`` writes (TOML text, for ``load(..., with)``
            or the command line's ``--with``).
        note: what the fit chose on its own (a thermal fit of a still-air configuration fits a
            constant h), or None.
    """

    __slots__ = ("command", "report", "fragment", "note", "_series")

    def __init__(self, command: str, data: Tuple[str, str, str], note: Optional[str] = None):
        import json

        report, fragment, series = data
        self.command = command
        self.report: Dict[str, Any] = json.loads(report)
        self.fragment: str = fragment
        self.note = note
        self._series: List[Dict[str, Any]] = json.loads(series)
        _warn(self.report.get("warnings", []))

    def __getstate__(self) -> Dict[str, Any]:
        return {k: getattr(self, k) for k in self.__slots__}

    def __setstate__(self, state: Dict[str, Any]) -> None:
        for k in self.__slots__:
            setattr(self, k, state[k])

    def __repr__(self) -> str:
        return (
            f"<smasim.Fit {self.command}: {len(self.keys)} parameters, "
            f"{self.report['evaluations']} evaluations, residual RMS {self.report['residual_rms']:.4g}>"
        )

    @property
    def keys(self) -> List[str]:
        """The fitted keys, in the report's order."""
        return [p["key"] for p in self.report["parameters"]]

    @property
    def values(self) -> Dict[str, float]:
        return {p["key"]: p["value"] for p in self.report["parameters"]}

    @property
    def std_errors(self) -> Dict[str, Optional[float]]:
        return {p["key"]: p["std_error"] for p in self.report["parameters"]}

    @property
    def intervals(self) -> Dict[str, Optional[Tuple[float, float]]]:
        return {
            p["key"]: (tuple(p["ci95"]) if p["ci95"] is not None else None)  # type: ignore[misc]
            for p in self.report["parameters"]
        }

    @property
    def correlation(self) -> np.ndarray:
        return np.array(
            [[np.nan if v is None else v for v in row] for row in self.report["correlation"]], dtype=float
        )

    @property
    def warnings(self) -> List[str]:
        return list(self.report["warnings"])

    @property
    def residuals(self) -> Dict[str, np.ndarray]:
        """Every data point: ``series`` (label), ``x`` (temperature K or time s), ``measured``,
        ``model`` and ``residual`` (model − measured), SI; ``pandas.DataFrame(fit.residuals)``."""
        label: List[str] = []
        x: List[float] = []
        measured: List[float] = []
        model: List[float] = []
        for s in self._series:
            label += [s["label"]] * len(s["x"])
            x += s["x"]
            measured += s["measured"]
            model += s["model"]
        m, f = np.array(measured, dtype=float), np.array(model, dtype=float)
        return {
            "series": np.array(label, dtype=object),
            "x": np.array(x, dtype=float),
            "measured": m,
            "model": f,
            "residual": f - m,
        }

    def to_pandas(self) -> "Any":
        """The residuals as a pandas DataFrame (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Fit.to_pandas needs pandas: pip install pandas") from e
        return pd.DataFrame(self.residuals)

    def write(self, path: Union[str, os.PathLike]) -> None:
        """Writes the fragment (what ``--write FILE`` writes)."""
        Path(path).write_text(self.fragment)

    def plot(self, ax: Any = None) -> Any:
        """Data (points) against the fitted model (lines), one colour per series (needs matplotlib);
        returns the axes."""
        try:
            import matplotlib.pyplot as plt
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Fit.plot needs matplotlib: pip install matplotlib") from e
        if ax is None:
            _, ax = plt.subplots()
        for s in self._series:
            (line,) = ax.plot(s["x"], s["model"], label=f"{s['label']} (model)")
            ax.plot(s["x"], s["measured"], ".", color=line.get_color(), markersize=3, label=f"{s['label']} (data)")
        first = self._series[0] if self._series else {"x_quantity": "", "x_unit": "", "quantity": "", "unit": ""}
        ax.set_xlabel(f"{first['x_quantity']} ({first['x_unit']})")
        ax.set_ylabel(f"{first['quantity']} ({first['unit']})")
        ax.legend(fontsize="small")
        return ax


def _str_list(v: Union[str, Sequence[str], None]) -> List[str]:
    if v is None:
        return []
    if isinstance(v, str):
        return [v]
    return [str(x) for x in v]


def fit_isobaric(
    paths: Union[str, os.PathLike, Sequence[Union[str, os.PathLike]]],
    config: Optional[Scenario] = None,
    *,
    material: str = "flexinol-lt",
    moduli: bool = False,
    params: Union[str, Sequence[str], None] = None,
    fix: Union[str, Sequence[str], None] = None,
    starts: int = 3,
    seed: int = 1,
) -> Fit:
    """``smasim fit isobaric PATHS``: transformation temperatures, stress slopes and the
    transformation-strain law from isobaric cycles. Each path is a file with a stress column, or
    ``"FILE@150MPa"``. ``config`` starts from a scenario's material instead of the preset
    ``material``; ``params`` adds keys (``KEY`` or ``KEY=LOW..HIGH``); ``fix`` keeps keys at their
    start. The values equal the command line's ``--json`` ones to the last digit.
    """
    files = [os.fspath(paths)] if isinstance(paths, (str, os.PathLike)) else [os.fspath(p) for p in paths]
    native = config._native if config is not None else None
    data = _smasim.fit_isobaric(
        files, native, material, bool(moduli), _str_list(params), _str_list(fix), int(starts), int(seed)
    )
    return Fit("isobaric", data)


def fit_thermal(
    scenario: Scenario,
    data: Union[str, os.PathLike],
    *,
    params: Union[str, Sequence[str], None] = None,
    starts: int = 3,
    seed: int = 1,
) -> Fit:
    """``smasim fit thermal CONFIG DATA``: the cooling and the resistivities from a heating trace
    (``time_s``, ``current_A`` or ``voltage_V``, and ``temperature_C`` or ``resistance_ohm``). A
    still-air configuration fits a constant h started from the correlation (``Fit.note`` says so)."""
    data_out, note = _smasim.fit_trace(
        "thermal", scenario._native, os.fspath(data), _str_list(params), [], int(starts), int(seed)
    )
    return Fit("thermal", data_out, note)


def fit_response(
    scenario: Scenario,
    data: Union[str, os.PathLike],
    params: Union[str, Sequence[str]],
    *,
    targets: Union[str, Sequence[str], None] = None,
    starts: int = 3,
    seed: int = 1,
) -> Fit:
    """``smasim fit response CONFIG DATA --param KEY...``: any numeric keys against the measured
    columns of a trace (``targets``: stroke, force, temperature, resistance, strain; default all)."""
    data_out, note = _smasim.fit_trace(
        "response", scenario._native, os.fspath(data), _str_list(params), _str_list(targets), int(starts), int(seed)
    )
    return Fit("response", data_out, note)
