"""A bare Simulation from Python: stepping, its state, the maps as zero-copy views, and a
Python controller checked against the closed-form unicycle; where a run ends, bare or not, and
a quiet one printing nothing."""

import ctypes
import math

import covsim
import numpy as np
import pytest
from conftest import kinematic_scene


@pytest.fixture
def small(source_dir):
    return covsim.load_scene(source_dir / "tests" / "scenes" / "small.yaml")


def test_state_after_steps(small):
    sim = covsim.Simulation(small)
    assert sim.t == 0.0 and sim.steps == 0 and sim.E == 1.0
    assert sim.step(10)
    assert sim.steps == 10
    assert sim.t == pytest.approx(0.1, abs=1e-12)
    assert sim.poses.shape == (2, 3) and sim.poses.dtype == np.float64
    assert sim.commands.shape == (2, 2) and sim.wanted.shape == (2, 2)
    assert sim.e.shape == (2,)
    assert sim.modes == ["coverage", "coverage"]
    # The robots moved from their start poses, and along their headings (unicycles).
    start = np.array([[2.5, 2.5], [7.5, 7.5]])
    moved = sim.poses[:, :2] - start
    assert np.all(np.linalg.norm(moved, axis=1) > 1e-5)
    assert np.allclose(np.abs(moved[:, 0]), np.abs(moved[:, 1]), rtol=1e-3)
    ranges, bearings = sim.rear(0)
    assert ranges.shape == bearings.shape == (16,)
    assert np.all(np.isnan(ranges) | (ranges > 0))
    assert np.all(np.abs(bearings) > math.pi - math.pi / 6 - 1e-9)
    assert sim.contacts == []
    # A copy: writing to it changes nothing in the simulation.
    p = sim.poses
    p[:] = 0
    assert not np.all(sim.poses == 0)


def test_run_until(small):
    sim = covsim.Simulation(small)
    sim.run(until=0.5)
    assert sim.steps == 50
    sim.run()
    assert sim.t == pytest.approx(small.duration, abs=1e-9)
    assert 0.0 < sim.E < 1.0


def test_maps_are_read_only_zero_copy_views(small):
    sim = covsim.Simulation(small)
    g = sim.grid
    assert (g["nx"], g["ny"], g["cell_size"]) == (100, 100, 0.1)
    q = sim.global_map
    q_again = sim.global_map
    own = sim.own_map(1)
    mask = sim.mask
    for a, dtype in ((q, np.float32), (own, np.float32), (mask, np.uint8)):
        assert a.shape == (g["ny"], g["nx"])
        assert a.dtype == dtype
        assert a.base is not None
        assert not a.flags.writeable
        with pytest.raises(ValueError):
            a[0, 0] = 1
    assert np.shares_memory(q, q_again)
    assert np.shares_memory(own, sim.own_map(1))
    assert not np.shares_memory(own, sim.own_map(0))
    assert q.max() == 0.0 and own.max() == 0.0
    assert mask.min() == 1  # small.yaml has no obstacles
    sim.step(20)
    # The arrays read before the steps see the new values.
    assert q.max() > 0.0 and own.max() > 0.0
    assert np.allclose(q, sim.own_map(0) + own, atol=1e-5)
    # E is the fraction of D below C* in the view.
    covered = np.count_nonzero((q >= g["c_star"]) & (mask == 1)) / np.count_nonzero(mask)
    assert 1.0 - covered == pytest.approx(sim.E, abs=1e-12)


def test_map_view_keeps_the_simulation_alive(small):
    sim = covsim.Simulation(small)
    sim.step(20)
    q = sim.global_map
    expected = q.copy()
    del sim
    assert np.array_equal(q, expected)
    assert q.base is not None


def test_tiled_own_maps_come_as_copies_of_the_same_values(small):
    tiled = covsim.Simulation(small, dense_own_maps=False)
    dense = covsim.Simulation(small)
    before = tiled.own_map(0)  # before any footprint: no cell held yet
    tiled.step(20)
    dense.step(20)
    own = tiled.own_map(0)
    assert before.max() == 0.0 and own.max() > 0.0
    assert own.shape == (100, 100) and own.dtype == np.float32
    assert not np.shares_memory(own, tiled.own_map(0))
    assert np.array_equal(own, dense.own_map(0))
    assert np.array_equal(tiled.global_map, dense.global_map)


class Straight:
    """Constant [u, omega] for every robot it drives."""

    def __init__(self, u, omega):
        self.u, self.omega = u, omega
        self.calls = 0

    def command(self, obs):
        self.calls += 1
        return np.tile([self.u, self.omega], (len(obs.ids), 1))


def unicycle(p0, u, omega, t):
    x, y, th = p0
    if omega == 0.0:
        return x + u * t * math.cos(th), y + u * t * math.sin(th), th
    th1 = th + omega * t
    return (x + u / omega * (math.sin(th1) - math.sin(th)),
            y - u / omega * (math.cos(th1) - math.cos(th)), th1)


def test_constant_command_matches_the_closed_form_unicycle():
    starts = [(10.0, 10.0, 0.3), (30.0, 30.0, -2.0), (10.0, 30.0, 1.0)]
    sim = covsim.Simulation(kinematic_scene(starts, duration=5.0))
    ctrl = Straight(0.5, 0.2)
    sim.set_controller(ctrl, robots=[0, 2])
    sim.run()
    assert ctrl.calls == 500
    for i in (0, 2):
        x, y, th = unicycle(starts[i], 0.5, 0.2, sim.t)
        assert sim.poses[i, 0] == pytest.approx(x, abs=1e-9)
        assert sim.poses[i, 1] == pytest.approx(y, abs=1e-9)
        assert math.remainder(sim.poses[i, 2] - th, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    assert sim.modes[0] == "external" and sim.modes[2] == "external"
    assert sim.modes[1] != "external"
    assert np.array_equal(sim.commands[[0, 2]], [[0.5, 0.2], [0.5, 0.2]])


def test_straight_line_and_giving_the_robots_back():
    sim = covsim.Simulation(kinematic_scene([(5.0, 5.0, 0.0)], duration=5.0))
    sim.set_controller(Straight(1.0, 0.0))
    sim.step(100)
    assert sim.poses[0] == pytest.approx([6.0, 5.0, 0.0], abs=1e-9)
    sim.set_controller(None)
    sim.step(1)
    assert sim.modes[0] != "external"


def test_observation_holds_the_robots_state():
    seen = {}

    class Probe:
        def command(self, obs):
            seen.update(t=obs.t, step=obs.step, dt=obs.dt, ids=obs.ids.copy(),
                        poses=obs.poses.copy(), e=obs.e.copy(), sums=obs.sums.copy(),
                        rear=obs.rear.copy(), neighbours=obs.neighbours,
                        q=obs.global_map, own=obs.own_map(0))
            seen["obs"] = obs
            return np.zeros((len(obs.ids), 2))

    starts = [(10.0, 10.0, 0.0), (11.0, 10.0, 0.0)]
    sim = covsim.Simulation(kinematic_scene(starts))
    sim.step(3)
    sim.set_controller(Probe(), robots=[1])
    sim.step()
    assert seen["step"] == 4 and seen["t"] == pytest.approx(0.03) and seen["dt"] == 0.01
    assert seen["ids"].tolist() == [1]
    assert seen["poses"].shape == (1, 3) and seen["sums"].shape == (1, 3)
    assert seen["e"].shape == (1,) and seen["e"][0] > 0
    assert seen["rear"].shape[0] == 1
    # Robot 0 is a metre behind robot 1: its rear fan and its neighbours see it.
    assert np.nanmin(seen["rear"]) < 1.0
    assert [n["id"] for n in seen["neighbours"][0]["robots"]] == [0]
    assert seen["neighbours"][0]["robots"][0]["radius"] == 0.4  # robots.body_radius
    assert seen["q"].shape == (400, 400) and np.shares_memory(seen["q"], sim.global_map)
    assert np.shares_memory(seen["own"], sim.own_map(1))
    with pytest.raises(RuntimeError, match="only there during the command"):
        seen["obs"].scene_commands()


def test_absurd_arguments_are_refused_with_their_name(small):
    class Still:
        def command(self, obs):
            return np.zeros((len(obs.ids), 2))

    sim = covsim.Simulation(small)
    with pytest.raises(ValueError, match="named twice"):
        sim.set_controller(Still(), robots=[0, 0])
    with pytest.raises(ValueError, match="does not exist"):
        sim.set_controller(Still(), robots=[99])
    with pytest.raises(ValueError, match="negative"):
        sim.step(-1)
    with pytest.raises(ValueError, match="not a finite time"):
        sim.run(until=float("nan"))
    sim.step(2)
    with pytest.raises(ValueError, match="before the simulation's time"):
        sim.run(until=0.0)
    for threads in (0, -3, 10**6):
        with pytest.raises(ValueError, match="threads"):
            covsim.Simulation(small, threads=threads)
    assert sim.steps == 2


def test_step_returns_false_at_the_scenes_end_bare_or_not(tmp_path):
    scene = covsim.load_scene(kinematic_scene([(5.0, 5.0, 0.0)], duration=0.5))  # 50 steps
    bare = covsim.Simulation(scene)
    written = covsim.Simulation(scene, out=tmp_path / "run")
    for sim in (bare, written):
        assert sim.step(49)
        assert not sim.step()  # the step that reaches t = duration
        assert sim.steps == 50 and sim.t == pytest.approx(0.5, abs=1e-12)
    assert written.closed
    # A bare simulation takes no step past its end either.
    assert not bare.step(10) and bare.steps == 50
    bare.run(until=2.0)
    assert bare.steps == 50
    looped = covsim.Simulation(scene)
    n = 1
    while looped.step():
        n += 1
    assert n == looped.steps == 50
    assert not covsim.Simulation(scene).step(80)


def test_stop_when_covered_ends_bare_and_written_runs_alike(small, tmp_path):
    # E at 4 s of small.yaml as the threshold: D counts as covered in the middle of the run.
    probe = covsim.Simulation(small)
    probe.run(until=4.0)
    scene = covsim.load_scene(small.source, {"stop_when_covered": True,
                                             "covered_threshold": probe.E})
    bare = covsim.Simulation(scene)
    assert not bare.step(1000)
    bare_steps = bare.steps
    assert 0 < bare_steps <= 400
    assert not bare.step()
    written = covsim.Simulation(scene, out=tmp_path / "run")
    written.run()
    assert written.closed and written.steps == bare_steps
    assert written.summary()["coverage"]["time_to_covered"] == pytest.approx(bare.t)


def printed(capfd):
    # std::cout goes through C's stdout buffer, which a pipe or file keeps until flushed.
    ctypes.CDLL(None).fflush(None)
    return capfd.readouterr()


class StopAt:
    def __init__(self, step):
        self.step = step

    def command(self, obs):
        if obs.step == self.step:
            raise KeyboardInterrupt
        return np.zeros((len(obs.ids), 2))


def test_quiet_prints_nothing(tmp_path, capfd):
    # A heatmap time past the end is a warning of the run; the rest is what a run says when it
    # replaces an earlier one, writes its folder, is interrupted or fails.
    scene = covsim.load_scene(kinematic_scene(
        [(5.0, 5.0, 0.0), (20.0, 20.0, 0.0)], duration=0.3,
        outputs={"record_every": 0.1, "heatmap_times": [99]}))
    printed(capfd)
    out = tmp_path / "run"
    with covsim.Simulation(scene, out=out) as sim:
        sim.run()
    with covsim.Simulation(scene, out=out, overwrite=True) as sim:
        assert not sim.step(100)
    assert sim.summary()["warnings"]  # the warning is there, only not printed
    captured = printed(capfd)
    assert (captured.out, captured.err) == ("", "")

    sim = covsim.Simulation(scene, out=out, overwrite=True)
    sim.set_controller(StopAt(step=3))
    with pytest.raises(KeyboardInterrupt):
        sim.run()
    with pytest.raises(ZeroDivisionError):
        with covsim.Simulation(scene, out=out, overwrite=True):
            raise ZeroDivisionError
    bare = covsim.Simulation(scene)
    bare.run()
    captured = printed(capfd)
    assert (captured.out, captured.err) == ("", "")

    # Not quiet: what `covsim run` prints, so the capture above would have seen it.
    with covsim.Simulation(scene, out=out, overwrite=True, quiet=False) as sim:
        sim.run()
    captured = printed(capfd)
    assert f"covsim: outputs in {out}" in captured.out
    assert "covsim: warning: outputs.heatmap_times" in captured.err
    assert "covsim: replacing the earlier run" in captured.err
