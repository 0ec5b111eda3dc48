"""The Python module against the command line: the same computations give the same numbers,
compared exactly (the CSV tables hold shortest round-trip numbers, the JSON documents
numbers that read back to the same double), and bad input the same errors."""

import csv
import json
import os
import pathlib
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import kytoon

REPO = pathlib.Path(__file__).resolve().parents[2]
SCENARIO = REPO / "scenarios" / "lrc-reference.toml"
CLI = os.environ.get("KYTOON_CLI", str(REPO / "build" / "app" / "kytoon"))


def run_cli(*args):
    done = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done.stdout


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: [r[i] for r in rows[1:]] for i, name in enumerate(rows[0])}


def numbers(cells):
    return np.array([float(c) if c != "" else np.nan for c in cells])


def read_json(path):
    with open(path) as f:
        return json.load(f)


def test_load_reads_the_scenario_as_the_commands_do():
    s = kytoon.load(SCENARIO)
    assert s.title == "LRC balloon - reference configuration"
    assert s.source == str(SCENARIO)
    assert s.axes == ["longitudinal", "lateral"]
    assert list(s.speeds) == [float(v) for v in range(1, 52)]
    assert s.parameters["SHR"]["value"] == 0.38 and s.parameters["SHR"]["given"]
    t = s.with_parameters(CLC=90, SHR=0.4)
    assert t.parameters["CLC"]["value"] == 90.0 and t.parameters["SHR"]["value"] == 0.4
    assert s.parameters["SHR"]["value"] == 0.38  # the original is unchanged
    assert [c.number for c in kytoon.load_all(SCENARIO)] == [1]


def test_scenario_from_a_dict_goes_through_the_scenario_reader():
    s = kytoon.scenario({"title": "short", "axes": ["longitudinal"],
                         "speeds": {"list": [10, 20]}, "CLC": 90, "SHR": 0.38,
                         "options": {"cm_alphadot": "listing"}})
    assert s.title == "short" and s.axes == ["longitudinal"] and list(s.speeds) == [10.0, 20.0]
    assert s.parameters["CLC"]["value"] == 90.0 and s.parameters["CLC"]["given"]
    assert "[parameters]" in s.toml
    several = kytoon.scenario({"title": "base", "case": [{"title": "a"}, {"title": "b"}]},
                              case="b")
    assert several.title == "b" and several.number == 2 and several.cases == 2


def test_sweep_equals_the_cli_tables_bit_for_bit(tmp_path):
    run_cli("sweep", SCENARIO, "--axis", "longitudinal", "--set", "CLC=90", "--out",
            tmp_path / "cli")
    got = kytoon.sweep(kytoon.load(SCENARIO).with_parameters(CLC=90), axis="longitudinal")
    assert list(got) == ["longitudinal"]
    axis = got["longitudinal"]
    cli = tmp_path / "cli" / "longitudinal"
    roots = read_csv(cli / "roots.csv")
    for column in ("V", "re", "im"):
        assert axis["roots"][column].dtype == np.float64
        assert np.array_equal(axis["roots"][column], numbers(roots[column]))
    assert axis["roots"]["mode"] == roots["mode"]
    assert axis["roots"]["name"] == roots["name"]
    critical = read_csv(cli / "critical.csv")
    assert np.array_equal(axis["critical"]["V"], numbers(critical["V"]))
    assert len(critical["V"]) > 0
    for table in ("modes", "tether", "events", "margins", "mode_table"):
        cells = read_csv(cli / f"{table}.csv")
        assert list(axis[table]) == list(cells), table
        for column, values in cells.items():
            mine = axis[table][column]
            if isinstance(mine, np.ndarray):
                assert np.array_equal(mine, numbers(values), equal_nan=True), (table, column)
            else:
                assert mine == values, (table, column)
    assert axis["summary"] == read_json(cli / "summary.json")


def test_sweep_of_the_linearized_model_equals_the_cli(tmp_path):
    s = kytoon.scenario({"title": "three speeds", "axes": ["longitudinal"],
                         "speeds": {"list": [10, 20, 30]}})
    (tmp_path / "s.toml").write_text(s.toml)
    run_cli("sweep", tmp_path / "s.toml", "--model", "linearized", "--nodes", "6", "--out",
            tmp_path / "cli")
    got = kytoon.sweep(s, model="linearized", nodes=6)["longitudinal"]
    roots = read_csv(tmp_path / "cli" / "longitudinal" / "roots.csv")
    assert np.array_equal(got["roots"]["re"], numbers(roots["re"]))
    assert got["summary"]["case"]["source"] == "dict"
    assert got["summary"]["model"]["name"] == "linearized"


def test_linearize_equals_the_cli_eigenvalues(tmp_path):
    run_cli("linearize", SCENARIO, "--speed", 20, "--nodes", 6, "--out", tmp_path / "cli")
    got = kytoon.linearize(SCENARIO, 20, nodes=6)
    cells = read_csv(tmp_path / "cli" / "eigenvalues.csv")
    assert np.array_equal(got["eigenvalues"].real, numbers(cells["re"]))
    assert np.array_equal(got["eigenvalues"].imag, numbers(cells["im"]))
    for column, values in cells.items():
        mine = got["table"][column]
        if isinstance(mine, np.ndarray):
            assert np.array_equal(mine, numbers(values), equal_nan=True), column
        else:
            assert mine == values, column
    matrix = read_csv(tmp_path / "cli" / "state_matrix.csv")
    assert got["states"] == matrix["row"]
    n = len(got["states"])
    assert got["state_matrix"].shape == (n, n)
    for j, name in enumerate(got["states"]):
        assert np.array_equal(got["state_matrix"][:, j], numbers(matrix[name]))
    assert got["document"] == read_json(tmp_path / "cli" / "linearization.json")
    # The eigenvectors are those of the state matrix: A v = lambda v. Tolerance: the
    # residual of a double-precision eigensolver, relative to |A| |v|.
    a, v, w = got["state_matrix"], got["eigenvectors"], got["eigenvalues"]
    assert np.linalg.norm(a @ v - v * w) <= 1e-9 * np.linalg.norm(a) * np.linalg.norm(v)


def test_simulate_response_equals_the_cli_summary(tmp_path):
    run_cli("simulate", SCENARIO, "--speed", 20, "--duration", 2, "--pitch", 2,
            "--tether-interval", 0.5, "--nodes", 6, "--out", tmp_path / "cli")
    got = kytoon.simulate(SCENARIO, speed=20, duration=2, pitch=2, tether_interval=0.5, nodes=6)
    summary = read_json(tmp_path / "cli" / "summary.json")
    assert got["response"] == summary["response"]
    assert got["summary"] == summary
    trajectory = read_csv(tmp_path / "cli" / "trajectory.csv")
    assert list(got["trajectory"]) == list(trajectory)
    for column, values in trajectory.items():
        assert np.array_equal(got["trajectory"][column], numbers(values)), column
    tether = read_csv(tmp_path / "cli" / "tether.csv")
    for column, values in tether.items():
        assert np.array_equal(got["tether"][column], numbers(values)), column


def test_crosscheck_at_one_speed_equals_crosscheck_json(tmp_path):
    run_cli("crosscheck", SCENARIO, "--axis", "longitudinal", "--speed", 20, "--mode",
            "least-stable", "--nodes", 6, "--out", tmp_path / "cli")
    got = kytoon.crosscheck(SCENARIO, 20, axis="longitudinal", nodes=6)
    table = got.pop("table")
    assert got == read_json(tmp_path / "cli" / "crosscheck.json")
    cells = read_csv(tmp_path / "cli" / "crosscheck.csv")
    assert list(table) == list(cells)
    for column, values in cells.items():
        if isinstance(table[column], np.ndarray):
            assert np.array_equal(table[column], numbers(values), equal_nan=True), column
        else:
            assert table[column] == values, column
    assert not any(p.name.startswith("response") for p in tmp_path.iterdir())


def test_dynalist_runs_the_sample_deck(tmp_path):
    deck = REPO / "scenarios" / "dynalist-sample-1.deck"
    got = kytoon.dynalist(deck, tmp_path / "run")
    assert got["summary"] == read_json(tmp_path / "run" / "summary.json")
    assert "system/roots" in got["tables"]
    roots = read_csv(tmp_path / "run" / "system" / "roots.csv")
    assert np.array_equal(got["tables"]["system/roots"]["re"], numbers(roots["re"]))


def test_input_errors_name_file_line_and_key(tmp_path):
    deck = tmp_path / "bad.deck"
    deck.write_text("BAD DECK\n $LONGDTA VMIN=1., NVEL=3, DELV=1., CLC=abc$\n")
    with pytest.raises(kytoon.InputError) as e:
        kytoon.load(deck)
    assert e.value.file == str(deck) and e.value.line == 2 and e.value.key == "CLC"
    assert str(e.value).startswith(f"{deck}:2: CLC: ")
    with pytest.raises(kytoon.InputError) as e:
        kytoon.scenario({"speeds": {"vmin": 1, "dleva": 2}})
    assert e.value.file == "dict" and e.value.line > 0 and "dleva" in e.value.key
    with pytest.raises(kytoon.InputError) as e:
        kytoon.scenario({"CLX": 90})
    assert e.value.file == "dict" and "CLX" in e.value.key
    with pytest.raises(kytoon.InputError) as e:
        kytoon.load(SCENARIO).with_parameters(CLX=90)
    assert e.value.key == "CLX" and "did you mean" in e.value.detail
    with pytest.raises(kytoon.InputError) as e:
        kytoon.simulate(SCENARIO, speed=20, duration=1, nodes=1)
    assert e.value.file == "argument" and e.value.key == "nodes"
    assert isinstance(e.value, kytoon.Error)


def test_wrong_argument_types_are_python_errors():
    with pytest.raises(TypeError):
        kytoon.load(42)
    with pytest.raises(TypeError):
        kytoon.load(SCENARIO).with_parameters(CLC="ninety")
    with pytest.raises(ValueError):
        kytoon.sweep(SCENARIO, axis="sideways")
    with pytest.raises(ValueError):
        kytoon.sweep(SCENARIO, nodes=6)  # a setting of the linearized model only
    with pytest.raises(TypeError):
        kytoon.simulate(SCENARIO, speed=20, duration=1, spead=3)


def test_numerical_error():
    # A simulation asked for more accuracy than double precision gives.
    with pytest.raises(kytoon.NumericalError) as e:
        kytoon.simulate(SCENARIO, speed=20, duration=1, rtol=1e-300, atol=1e-300)
    assert isinstance(e.value, kytoon.Error) and str(e.value)


def test_the_gil_is_released_during_a_computation():
    # A Python thread records the time of each turn of its loop while this thread runs a
    # simulation. A call that kept the GIL would let no turn happen while it computes; the
    # middle 80 % of the call leaves out its start and its conversion of the results, which
    # hold the GIL. (The scenario is loaded and NumPy imported before, so that no file is
    # read during the call: reading one releases the GIL by itself.)
    s = kytoon.load(SCENARIO)
    stamps, stop = [], threading.Event()

    def spin():
        while not stop.is_set():
            stamps.append(time.perf_counter())

    t = threading.Thread(target=spin)
    t.start()
    try:
        time.sleep(0.05)
        t0 = time.perf_counter()
        kytoon.simulate(s, speed=20, duration=300, pitch=2, nodes=6)
        t1 = time.perf_counter()
    finally:
        stop.set()
        t.join()
    margin = 0.1 * (t1 - t0)
    assert sum(t0 + margin < x < t1 - margin for x in stamps) > 100
