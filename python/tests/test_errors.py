"""Bad input raises Python exceptions carrying file, line, key and message."""

import math

import pytest

import smasim


def test_exception_hierarchy():
    assert issubclass(smasim.ConfigError, smasim.InputError)
    assert issubclass(smasim.InputError, smasim.SmasimError)
    assert issubclass(smasim.RunError, smasim.SmasimError)
    assert issubclass(smasim.SmasimError, Exception)
    assert not issubclass(smasim.RunError, smasim.InputError)


def test_bad_value_in_a_file_names_file_line_and_key(tmp_path):
    text = smasim.example("prototype").text
    lines = text.splitlines()
    i = next(k for k, l in enumerate(lines) if l.strip().startswith("notches"))
    lines[i] = "notches = 1"
    p = tmp_path / "bad.toml"
    p.write_text("\n".join(lines) + "\n")
    with pytest.raises(smasim.ConfigError) as e:
        smasim.load(p)
    err = e.value
    assert err.file == str(p)
    assert err.line == i + 1
    assert err.key == "actuator.notches"
    assert err.message and err.message in str(err)
    assert str(err).startswith(f"{p}:{i + 1}: key `actuator.notches`")


def test_malformed_toml_text():
    with pytest.raises(smasim.ConfigError) as e:
        smasim.load("[actuator]\ndisks = = 3\n")
    assert e.value.file == "<string>"
    assert e.value.line == 2


def test_unknown_key_in_a_dict():
    with pytest.raises(smasim.ConfigError) as e:
        smasim.load({"actuator": {"no_such_key": 1}})
    assert e.value.file == "<dict>"
    assert e.value.key == "actuator.no_such_key"


def test_bad_set_names_the_set():
    with pytest.raises(smasim.ConfigError) as e:
        smasim.example("prototype", set={"actuator.disks": 0})
    assert e.value.file == "--set actuator.disks=0"
    assert e.value.line is None
    assert e.value.key == "actuator.disks"
    with pytest.raises(smasim.ConfigError) as e:
        smasim.example("prototype", set=["no-equals-sign"])
    assert e.value.key is None


def test_missing_file_and_unknown_example(tmp_path):
    with pytest.raises(smasim.ConfigError) as e:
        smasim.load(tmp_path / "nope.toml")
    assert e.value.file.endswith("nope.toml")
    with pytest.raises(smasim.InputError, match="no example `no-such-example`; known: "):
        smasim.example("no-such-example")


def test_overheating_is_a_run_error():
    sc = smasim.example("prototype", set={"drive.current": "20 A"})
    with pytest.raises(smasim.RunError, match="max_temperature") as e:
        sc.simulate()
    assert e.value.message in str(e.value)


def test_bad_arguments_are_input_errors():
    sc = smasim.example("prototype")
    with pytest.raises(smasim.InputError):
        sc.curves(fractions=[1.5])
    with pytest.raises(smasim.InputError):
        sc.curves(extension="3 mm..1 mm:10")
    with pytest.raises(smasim.InputError):
        sc.curves(temperatures=["hot"])
    with pytest.raises(smasim.InputError):
        smasim.sweep(sc, "actuator.disks=6..10:3", "no_such_metric")
    with pytest.raises(smasim.InputError):
        smasim.sweep(sc, "actuator.nothing=1..2:2", "gain")
    with pytest.raises(smasim.InputError):
        smasim.design(force="1 N", stroke="2 mm", diameter="6 mm", length="13 mm", objective="cheapest")
    with pytest.raises(smasim.InputError):
        smasim.design(force="1 N", stroke="2 mm", diameter="6 mm", length="13 mm", material="steel")
    with pytest.raises(smasim.InputError):
        smasim.design(force="1 N", stroke="2 kg", diameter="6 mm", length="13 mm")
    with pytest.raises(smasim.InputError):
        smasim.compare(diameter="6 mm", length="13 mm", stroke="3 mm", medium="vacuum")
    with pytest.raises(TypeError):
        smasim.load(42)


def test_curves_and_sweep_are_refused_by_the_clis_own_rules(cli):
    """The application layer checks Python's curves and sweep: what the CLI refuses, they refuse
    with the same words."""
    sc = smasim.example("prototype")
    cases = [
        (lambda: sc.curves(extension="0 mm..2 mm:1"),
         ["curves", "--example", "prototype", "--extension", "0 mm..2 mm:1"],
         "at least 2 points"),
        (lambda: sc.curves(fractions=[0.1] * 101),
         ["curves", "--example", "prototype", "--fractions", ",".join(["0.1"] * 101)],
         "at most 100"),
        (lambda: smasim.sweep(sc, ["actuator.gap=1 mm..4 mm:3"] * 2, "gain"),
         ["sweep", "--example", "prototype", "--vary", "actuator.gap=1 mm..4 mm:3",
          "--vary", "actuator.gap=1 mm..4 mm:3", "--metric", "gain"],
         "given twice"),
        (lambda: smasim.sweep(sc, "actuator.gap=1 mm..4 mm:3", "gain,gain"),
         ["sweep", "--example", "prototype", "--vary", "actuator.gap=1 mm..4 mm:3",
          "--metric", "gain", "--metric", "gain"],
         "given twice"),
    ]
    with pytest.raises(smasim.InputError, match="not both"):
        sc.curves(fractions=[0.5], temperatures=["20 degC"])
    for call, argv, words in cases:
        with pytest.raises(smasim.InputError, match=words):
            call()
        p = cli(*argv, check=False)
        assert p.returncode == 2, argv
        assert words in p.stderr, (argv, p.stderr)


def test_stepping_errors():
    sim = smasim.example("prototype").simulation()
    with pytest.raises(smasim.InputError):
        sim.advance_to(math.nan)
    with pytest.raises(smasim.InputError):
        sim.set_current(math.inf)
    with pytest.raises(smasim.InputError):
        sim.set_current(0.1, unit=5)
    sim.finish()
    with pytest.raises(smasim.InputError, match="finished"):
        sim.advance_to(0.1)


def test_load_refuses_a_fifo_and_a_device_as_the_command_line_does(tmp_path):
    """load() read a FIFO forever and /dev/zero until MemoryError."""
    import os

    fifo = tmp_path / "config.toml"
    os.mkfifo(fifo)
    for path in (fifo, "/dev/zero"):
        with pytest.raises(smasim.ConfigError) as e:
            smasim.load(path)
        assert "not a regular file" in e.value.message, e.value.message
        assert e.value.file == str(path)
