"""The module's contract: arrays, box, live changes, refusals, the same gas
as the command line, bit for bit."""

import math
import os
import signal
import threading
import time

import numpy as np
import pytest

import granular_gas as gg


def test_arrays_are_n_by_2_float64_in_the_box_and_fresh_copies():
    sim = gg.Simulation(preset="fig3", seed=3)
    sim.advance(0.5)
    p, v = sim.positions, sim.velocities
    for a in (p, v):
        assert isinstance(a, np.ndarray) and a.shape == (1089, 2) and a.dtype == np.float64
        assert a.flags.c_contiguous and a.flags.owndata
    box = sim.box
    assert box["Lx"] == box["Ly"] and box["dimensions"] == 2 and box["Lz"] == 0
    assert (p >= 0).all() and (p < box["Lx"]).all()
    p[:] = -1.0  # a copy: the gas is untouched
    assert (sim.positions >= 0).all()
    # the kinetic energy of the arrays is the temperature the module reports
    m, v_r = sim.params["m"], sim.params["v_r"]
    t = 0.5 * m * np.sum(v**2) / (sim.n * m * v_r**2)
    assert math.isclose(t, sim.temperature, rel_tol=1e-12)
    assert sim.diameter == 2 * sim.params["a"]
    # no two disks closer than a diameter (minimum image), to round-off
    d = sim.positions[:, None, :] - sim.positions[None, :, :]
    d -= box["Lx"] * np.round(d / box["Lx"])
    r2 = np.sum(d**2, axis=2) + np.eye(sim.n) * 1e9
    assert np.sqrt(r2.min()) > sim.diameter * (1 - 1e-9)


def test_the_box_is_freuds():
    import freud

    sim = gg.Simulation(preset="elastic", seed=1, n=400)
    sim.advance(0.1)
    box = gg.freud_box(sim)
    # (freud keeps its box and points in float32)
    assert box.is2D and math.isclose(box.Lx, sim.box["Lx"], rel_tol=1e-6)
    box_, points = gg.freud_system(sim)
    assert box_ == box and points.shape == (sim.n, 3) and np.all(points[:, 2] == 0)
    assert np.all(np.abs(points[:, :2]) <= sim.box["Lx"] / 2)
    # freud's neighbour search on our gas: the nearest neighbour of every
    # disk is at least a diameter away and within the box
    query = freud.locality.AABBQuery(sim.box, points)
    nlist = query.query(points, {"num_neighbors": 1, "exclude_ii": True}).toNeighborList()
    assert len(nlist) == sim.n
    assert nlist.distances.min() >= sim.diameter * (1 - 1e-4)


def test_same_seed_same_arrays_other_seed_other_arrays():
    a = gg.Simulation(preset="fig3", seed=11, n=200)
    b = gg.Simulation(preset="fig3", seed=11, n=200)
    c = gg.Simulation(preset="fig3", seed=12, n=200)
    for s in (a, b, c):
        s.advance(0.3)
    assert np.array_equal(a.positions, b.positions) and np.array_equal(a.velocities, b.velocities)
    assert not np.array_equal(a.positions, c.positions)


def test_advance_in_pieces_is_the_command_lines_run_bit_for_bit(cli, tmp_path):
    dump = tmp_path / "end.csv"
    cli("run", "--preset", "fig3", "--n", 100, "--seed", 3, "--t-end", 0.5, "--dump", dump)
    sim = gg.Simulation(preset="fig3", n=100, seed=3)
    for dt in (0.013, 0.2, 0.287):
        sim.advance(dt)
    assert sim.time == 0.5
    rows = np.loadtxt(dump, delimiter=",", comments="#", skiprows=5)
    assert np.array_equal(rows[:, :2], sim.positions)
    assert np.array_equal(rows[:, 2:], sim.velocities)
    sim.write_dump(tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_bytes() == dump.read_bytes()


def test_run_until_and_advance_refuse_going_back_or_non_finite_times():
    sim = gg.Simulation(preset="fig3", n=100)
    sim.run_until(0.2)
    assert sim.time == 0.2
    for call, value, shown in [(sim.run_until, 0.1, "0.1"), (sim.advance, -1.0, "-1"),
                               (sim.advance, float("nan"), "NaN"),
                               (sim.run_until, float("inf"), "inf")]:
        with pytest.raises(ValueError) as e:
            call(value)
        assert shown in str(e.value), str(e.value)
    assert sim.time == 0.2


def test_live_changes_take_effect_and_refusals_change_nothing():
    sim = gg.Simulation(preset="fig3", seed=2, n=300)
    sim.advance(1.0)
    t_mf = sim.t_mf
    sim.set(h_dr=4.0)
    # Eq. (4) at delta = 1: T_mf grows as H_dr^2
    assert math.isclose(sim.t_mf / t_mf, 16.0, rel_tol=1e-12)
    sim.set(r=0.8, delta=0.5)
    assert (sim.params["r"], sim.params["delta"], sim.params["h_dr"]) == (0.8, 0.5, 4.0)
    with pytest.raises(ValueError, match="1.5"):
        sim.set(r=0.7, h_dr=-1.5)  # the second refused: neither applied
    assert (sim.params["r"], sim.params["h_dr"]) == (0.8, 4.0)
    with pytest.raises(TypeError, match="n"):
        sim.set(n=10)
    with pytest.raises(TypeError):
        sim.set(r="0.5")
    t0 = sim.time
    sim.advance(0.5)
    assert sim.time > t0


def test_driving_beyond_three_halves_is_refused_at_build_and_stops_the_engine_live():
    with pytest.raises(gg.SimulationError, match="delta"):
        gg.Simulation(preset="fig3", n=100, delta=2.0)
    sim = gg.Simulation(preset="fig3", n=100)
    sim.set(delta=2.0)  # accepted as the window's slider accepts it
    with pytest.raises(gg.SimulationError):
        sim.advance(0.1)
    sim.set(delta=1.0)
    sim.advance(0.1)


@pytest.mark.parametrize(
    "kwargs, exception, shown",
    [
        ({"r": 1.5}, ValueError, "1.5"),
        ({"r": -0.1}, ValueError, "-0.1"),
        ({"r": float("nan")}, ValueError, "NaN"),
        ({"nu": 0.95}, ValueError, "0.95"),
        ({"n": 1}, ValueError, "1"),
        ({"n": -5}, ValueError, "-5"),
        ({"n": 10**8}, ValueError, "100000000"),
        ({"h_dr": -2.0}, ValueError, "-2"),
        ({"f_dr": 0.0}, ValueError, "f_dr"),
        ({"a": float("inf")}, ValueError, "inf"),
        ({"t_c": -1e-5}, ValueError, "-0.00001"),
        ({"seed": -1}, ValueError, "-1"),
        ({"equilibration": "gentle"}, ValueError, "gentle"),
        ({"preset": "fig9"}, ValueError, "fig9"),
        ({"r": "0.5"}, TypeError, "str"),
        ({"n": 100.0}, TypeError, "float"),
        ({"n": True}, TypeError, "bool"),
        ({"delta": None}, TypeError, "NoneType"),
        ({"radius": 1.0}, TypeError, "radius"),
        ({"t_end": 5.0}, TypeError, "t_end"),
    ],
)
def test_every_bad_value_and_type_raises_the_right_exception_naming_it(kwargs, exception, shown):
    with pytest.raises(exception) as e:
        gg.Simulation(**kwargs)
    message = str(e.value)
    assert shown.lower() in message.lower() or shown in message.replace("1e-5", "0.00001"), message


class Overdue(Exception):
    """The fail-safe's alarm: the interrupt was not seen."""


def test_ctrl_c_stops_advance_quickly_and_leaves_a_valid_gas():
    # Python's own Ctrl-C handler, whatever the environment set (a shell's
    # background job starts with SIGINT ignored), and an alarm that fails
    # the test rather than let it run for ever if the interrupt is missed
    def overdue(*_):
        raise Overdue("no KeyboardInterrupt within 10 s")

    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    before_alarm = signal.signal(signal.SIGALRM, overdue)
    signal.alarm(10)
    sim = gg.Simulation(preset="elastic", seed=1)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    started = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sim.advance(1e6)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, before_alarm)
        signal.signal(signal.SIGINT, before)
    waited = time.monotonic() - started
    assert waited < 0.3 + 1.0, waited
    t = sim.time
    assert 0 < t < 1e6
    e = sim.temperature
    sim.advance(0.01)
    assert math.isclose(sim.temperature, e, rel_tol=1e-9), "elastic: energy kept"


def test_run_returns_the_command_lines_json_report(cli):
    import json

    args = dict(preset="fig3", n=200, seed=4, t_end=3.0)
    report = gg.run(**args)
    p = cli("run", "--preset", "fig3", "--n", 200, "--seed", 4, "--t-end", 3.0, "--json")
    want = json.loads(p.stdout)
    clocks = {"wall_s", "engine_wall_s", "analysis_wall_s", "collisions_per_s",
              "engine_collisions_per_s"}
    assert set(report) == set(want)
    for key in set(want) - clocks:
        assert report[key] == want[key], key
    assert report["steady_state"] is not None and "stationary" in report["steady_state"]
    assert report["alpha"]["method"].startswith("count-weighted")
    with pytest.raises(ValueError, match="t_end"):
        gg.run(preset="fig3", t_end=-1.0)


def test_presets_are_listed_and_found():
    names = gg.presets()
    assert {"fig1a", "fig1b", "fig3", "homogeneous", "elastic"} <= set(names)
    for name in names:
        assert gg.Simulation(preset=name, n=16).n == 16


HOSTILE = [float("nan"), float("inf"), float("-inf"), 0.0, -0.0, -1.0, 1e-308, 1e308, 2**70,
           -(2**70), "1", None, True, [], 1.5]


@pytest.mark.parametrize("keyword", ["nu", "r", "delta", "h_dr", "f_dr", "a", "m", "v_r",
                                     "v_floor", "t_c", "t0", "t_equil", "seed", "n",
                                     "equilibration"])
def test_no_value_of_any_keyword_reaches_a_rust_panic(keyword):
    # Every value is either taken (and the gas built and advanced) or
    # refused with ValueError, TypeError or SimulationError; a
    # pyo3_runtime.PanicException (a BaseException) would fail the test.
    # Left out: values that ask for unbounded work and get it (10^308 s of
    # equilibration, 10^308 kicks a second, a driving or start temperature
    # that makes ~10^150 collisions in the 0.01 s advanced here).
    unbounded = {"h_dr": (1e308, 2**70), "f_dr": (1e308, 2**70), "t0": (1e308, 2**70),
                 "t_equil": (1e308, 2**70)}
    for value in HOSTILE:
        if value in unbounded.get(keyword, ()) and not isinstance(value, bool):
            continue
        try:
            sim = gg.Simulation(preset="fig3", n=64, **{keyword: value}) if keyword != "n" \
                else gg.Simulation(preset="fig3", n=value)
        except (ValueError, TypeError, gg.SimulationError):
            continue
        try:
            sim.advance(0.01)
        except gg.SimulationError:
            # stopped (runaway heating, collapse): it goes no further
            with pytest.raises(gg.SimulationError, match="stopped"):
                sim.advance(0.01)
            continue
        assert np.isfinite(sim.positions).all() and np.isfinite(sim.temperature)
