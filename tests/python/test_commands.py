"""The imperative API, set_commands + step: robots driven by commands given ahead of the step
go the way a command(obs) controller's would (the logs byte for byte), the commands hold for
one stepping call, every absurd input is refused with its name; and what a controller sees of
the safety layer's cuts and its neighbours."""

import csv
import filecmp

import covsim
import numpy as np
import pytest
from conftest import kinematic_scene

LOGS = ("timeseries.csv", "global.csv", "events.csv", "modes.csv")


def towards(poses, point, seed_noise):
    """(k, 2) [u, omega] steering each pose to `point`, with a little noise: commands that
    differ robot to robot and step to step."""
    d = np.asarray(point) - poses[:, :2]
    error = np.arctan2(d[:, 1], d[:, 0]) - poses[:, 2]
    error = np.arctan2(np.sin(error), np.cos(error))
    return np.column_stack((np.full(len(poses), 0.6), 2.0 * error)) + seed_noise


class Towards:
    """The same commands as a command(obs) controller."""

    def __init__(self, point, noise):
        self.point, self.noise = point, noise

    def command(self, obs):
        return towards(obs.poses, self.point, self.noise[obs.step - 1])


# The paper scene (paper mode, Bullet, the supervisor) and a safe-mode scene whose robots are
# sent at its obstacle, so that the safety layer cuts their commands.
CASES = {
    "panagou2015": ("scenes/panagou2015.yaml", {"time.duration": 8, "outputs.plots": False},
                    [0, 2, 3], (12.5, 12.5)),
    "small_obstacle": ("tests/scenes/small_obstacle.yaml", {"outputs.plots": False}, [0, 2],
                       (5.0, 5.0)),
}


@pytest.mark.parametrize("case", CASES)
def test_set_commands_gives_the_logs_of_the_same_controller(source_dir, tmp_path, case):
    path, overrides, ids, point = CASES[case]
    scene = covsim.load_scene(source_dir / path, overrides)
    steps = round(scene.duration / scene.dt)
    noise = np.random.default_rng(5).normal(0.0, 0.05, size=(steps, len(ids), 2))

    with covsim.Simulation(scene, out=tmp_path / "controller") as sim:
        sim.set_controller(Towards(point, noise), robots=ids)
        sim.run()
    with covsim.Simulation(scene, out=tmp_path / "commands") as sim:
        for k in range(steps):
            sim.set_commands(ids, towards(sim.poses[ids], point, noise[k]))
            running = sim.step()
        assert not running and sim.closed
    for name in LOGS:
        assert filecmp.cmp(tmp_path / "controller" / name, tmp_path / "commands" / name,
                           shallow=False), name
    with open(tmp_path / "commands" / "timeseries.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    for row in rows:
        if row["mode"] != "end":
            assert (row["mode"] == "external") == (int(row["robot"]) in ids), row
    if case == "small_obstacle":
        assert any("safety" in row["cuts"] for row in rows)


def test_commands_hold_for_the_next_call_only():
    # Ideal kinematic unicycles: 1 m/s for 10 steps of 0.01 s is 0.1 m exactly.
    sim = covsim.Simulation(kinematic_scene([(5.0, 5.0, 0.0), (20.0, 20.0, 0.0)]))
    sim.set_commands([0], [[1.0, 0.0]])
    sim.step(10)
    assert sim.poses[0] == pytest.approx([5.1, 5.0, 0.0], abs=1e-12)
    assert sim.modes[0] == "external" and sim.modes[1] != "external"
    sim.step()
    assert sim.modes[0] != "external"  # lapsed: the scene's controller again
    scene_command = sim.wanted[0].copy()
    assert not np.array_equal(scene_command, [1.0, 0.0])

    sim.set_commands([0], [[1.0, 0.0]])
    sim.set_commands([1], [[0.5, 0.0]])  # replaces: robot 0 is the scene's again
    sim.step()
    assert sim.modes == [sim.modes[0], "external"] and sim.modes[0] != "external"
    assert np.array_equal(sim.commands[1], [0.5, 0.0])

    sim.set_commands([1], [[0.5, 0.0]])
    sim.set_commands([], [])  # cleared
    sim.step()
    assert "external" not in sim.modes

    before = sim.poses[1].copy()
    sim.set_commands(np.array([1]), np.array([[2.0, 0.0]]))
    sim.run(until=sim.t + 0.1)  # run() holds them for all its steps
    assert sim.poses[1] - before == pytest.approx([0.2, 0.0, 0.0], abs=1e-9)


def test_commands_go_through_the_drive_and_the_safety_layer(source_dir):
    # The paper scene's Jackal drive: 2 m/s at most, and acceleration limits.
    sim = covsim.Simulation(covsim.load_scene(source_dir / "scenes" / "panagou2015.yaml"))
    sim.set_commands([1], [[100.0, 0.0]])
    sim.step()
    assert np.array_equal(sim.wanted[1], [100.0, 0.0])
    assert 0 < sim.commands[1][0] <= 2.0
    assert "drive_limit" in sim.cuts[1]
    # Safe mode: a robot sent straight at a cylinder is held off it, then the deadlock rule
    # turns it away.
    sim = covsim.Simulation(kinematic_scene(
        [(10.0, 10.0, 0.0)], duration=8, mode="safe",
        obstacles=[{"centre": [12.0, 10.0], "radius": 0.8}]))
    cuts = []
    for _ in range(800):
        sim.set_commands([0], [[0.5, 0.0]])
        sim.step()
        assert sim.safety_modified[0] == ("safety" in sim.cuts[0].split("+"))
        assert sim.deadlock[0] == ("deadlock" in sim.cuts[0].split("+"))
        cuts.append(sim.cuts[0])
    assert "safety" in cuts and "safety+deadlock" in cuts
    clearance = np.hypot(*(sim.poses[0][:2] - [12.0, 10.0])) - 0.8
    assert clearance > 0.4  # never into the cylinder (body radius 0.4)


class Still:
    def command(self, obs):
        return np.zeros((len(obs.ids), 2))


BAD = [
    (3, [[0, 0]], TypeError, r"ids = 3 \(int\) is not a sequence"),
    ("01", [[0, 0]], TypeError, r"ids = '01' \(str\) is not a sequence"),
    (None, [[0, 0]], TypeError, r"ids = None"),
    ([1.0], [[0, 0]], TypeError, r"ids\[0\] = 1.0 \(float\) is not a robot index"),
    ([True], [[0, 0]], TypeError, r"ids\[0\] = True \(bool\)"),
    ([np.bool_(True)], [[0, 0]], TypeError, r"ids\[0\] = True \(bool_\)"),
    ([[0]], [[0, 0]], TypeError, r"ids\[0\] = \[0\] \(list\)"),
    (np.array(1), [[0, 0]], TypeError, r"ids = array\(1\) \(ndarray\) is not a sequence"),
    ([np.array([1])], [[0, 0]], TypeError, r"ids\[0\] = array\(\[1\]\) \(ndarray\)"),
    ([-1], [[0, 0]], ValueError, r"ids\[0\] = -1 is negative.*0 to 2"),
    ([0, 3], [[0, 0], [0, 0]], ValueError, r"ids\[1\] = 3 is no robot: the scene has 3 robots"),
    ([2**80], [[0, 0]], ValueError, r"is no robot"),
    ([2, 1, 2], [[0, 0]] * 3, ValueError, r"ids\[2\] = 2 is named twice \(also ids\[0\]\)"),
    ([0, 1], [[0, 0]], ValueError, r"commands has shape \(1, 2\) for len\(ids\) = 2"),
    ([0], [0.5, 0.1], ValueError, r"commands has shape \(2,\)"),
    ([0], [[0.5, 0.1, 0.0]], ValueError, r"shape \(1, 3\)"),
    ([], [[0.5, 0.1]], ValueError, r"shape \(1, 2\) for len\(ids\) = 0"),
    ([0], [["0.5", "0.1"]], TypeError, r"commands holds <U3 values, not numbers"),
    ([0], [[True, False]], TypeError, r"commands holds bool values"),
    ([0], [[1j, 0]], TypeError, r"commands holds complex128"),
    ([0], None, TypeError, r"commands holds object values"),
    ([0], [[0.5], [0.1, 0.2]], TypeError, r"commands could not be read|object values"),
    ([0, 2], [[0.5, 0.1], [np.nan, 0.0]], ValueError,
     r"commands\[1\] = \[nan, 0\] for robot 2 is not finite"),
    ([1], [[0.5, -np.inf]], ValueError, r"commands\[0\] = \[0.5, -inf\] for robot 1"),
]


@pytest.mark.parametrize("ids, commands, error, match", BAD,
                         ids=[f"{i}:{m[:24]}" for i, (_, _, _, m) in enumerate(BAD)])
def test_absurd_commands_are_refused_with_their_name(ids, commands, error, match):
    sim = covsim.Simulation(kinematic_scene([(5, 5, 0), (20, 20, 0), (30, 5, 1)]))
    sim.set_commands([1], [[0.3, 0.0]])
    with pytest.raises(error, match=match) as info:
        sim.set_commands(ids, commands)
    assert str(info.value).startswith("set_commands(ids, commands): ")
    sim.step()  # a refused call changed nothing: the earlier commands still hold
    assert sim.modes[1] == "external" and np.array_equal(sim.commands[1], [0.3, 0.0])


def test_commands_and_a_controller_object_are_one_or_the_other(tmp_path):
    sim = covsim.Simulation(kinematic_scene([(5, 5, 0), (20, 20, 0)]))
    sim.set_controller(Still(), robots=[0])
    with pytest.raises(RuntimeError, match=r"set_commands\(\): the Python controller Still "
                                           r"drives robots .*set_controller\(None\)"):
        sim.set_commands([1], [[0.1, 0.0]])
    sim.set_controller(None)
    sim.set_commands([1], [[0.1, 0.0]])
    with pytest.raises(RuntimeError, match=r"set_controller\(\): commands given by "
                                           r"set_commands\(\) wait"):
        sim.set_controller(Still())
    sim.step()
    sim.set_controller(Still())  # the commands lapsed with the step

    class SetsCommands:
        def command(self, obs):
            sim.set_commands([0], [[0.1, 0.0]])

    sim.set_controller(SetsCommands())
    with pytest.raises(covsim.ControllerError) as info:
        sim.step()
    assert "inside a controller's command()" in str(info.value.__cause__)

    run = covsim.Simulation(kinematic_scene([(5, 5, 0)], duration=0.05), out=tmp_path / "r")
    assert run.step(10) is False and run.closed
    with pytest.raises(RuntimeError, match="closed"):
        run.set_commands([0], [[0.1, 0.0]])


def test_huge_commands_stay_finite(source_dir):
    # Finite however large: the drive bounds them as it bounds a controller's.
    sim = covsim.Simulation(covsim.load_scene(source_dir / "scenes" / "panagou2015.yaml"))
    sim.set_commands(range(5), np.full((5, 2), 1e300))
    sim.step(20)
    assert np.isfinite(sim.poses).all() and np.abs(sim.commands).max() <= 4.0


def test_observation_sees_the_cuts_of_the_last_step():
    seen = []

    class AtTheCylinder:
        def command(self, obs):
            seen.append((obs.step, obs.safety_modified.copy(), obs.deadlock.copy(), obs.cuts))
            return np.array([[0.5, 0.0]])

    sim = covsim.Simulation(kinematic_scene(
        [(10.0, 10.0, 0.0)], duration=6, mode="safe",
        obstacles=[{"centre": [12.0, 10.0], "radius": 0.8}]))
    sim.set_controller(AtTheCylinder())
    after = [(False, False, "")]  # the state before the first step: nothing cut
    while sim.step():
        after.append((sim.safety_modified[0], sim.deadlock[0], sim.cuts[0]))
    for step, safety, deadlock, cuts in seen:
        assert safety.dtype == bool and safety.shape == (1,) and isinstance(cuts, list)
        assert (safety[0], deadlock[0], cuts[0]) == after[step - 1], step
    assert any(s[1][0] for s in seen) and any(s[2][0] for s in seen)


def test_neighbours_keep_robots_and_obstacles_apart():
    seen = {}

    class Probe:
        def command(self, obs):
            seen["neighbours"] = obs.neighbours
            return np.zeros((len(obs.ids), 2))

    scene = kinematic_scene([(10.0, 10.0, 0.0), (11.5, 10.0, 0.0), (30.0, 30.0, 0.0)],
                            obstacles=[{"centre": [10.0, 12.0], "radius": 0.7}])
    scene["robots"]["body_radius"] = 0.3
    sim = covsim.Simulation(scene)
    assert sim.scene.body_radius == 0.3
    sim.set_controller(Probe())
    sim.step()
    first, second, far = seen["neighbours"]
    assert set(first) == {"robots", "obstacles"}
    assert [(n["id"], n["radius"]) for n in first["robots"]] == [(1, 0.3)]
    assert first["robots"][0]["position"] == pytest.approx((11.5, 10.0))
    assert set(first["robots"][0]) == {"id", "position", "velocity", "heading", "radius"}
    assert [(o["id"], o["radius"], o["position"]) for o in first["obstacles"]] == [
        (0, 0.7, (10.0, 12.0))]
    assert set(first["obstacles"][0]) == {"id", "position", "radius"}
    assert [n["id"] for n in second["robots"]] == [0]
    assert far == {"robots": [], "obstacles": []}
