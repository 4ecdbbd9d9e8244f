"""covsim.env: the PettingZoo-style parallel environment and its single-agent wrapper. The API
contract (keys, shapes, dtypes, spaces that hold the observations, how an episode ends), the
observation's layout against the simulation's state, the rewards as the errors' decrease,
reproducibility under a seed, and the refusal of absurd arguments."""

import json

import covsim
import numpy as np
import pytest
from conftest import kinematic_scene
from covsim.env import Box, CoverageEnv, CoverageGymEnv, observation_fields

PAPER = {"time.duration": 10}  # 1000 steps


@pytest.fixture
def paper(source_dir):
    return source_dir / "scenes" / "panagou2015.yaml"


def random_actions(env, rng):
    return {a: env.action_space(a).sample(rng) for a in env.agents}


def test_random_policy_keeps_the_contract_for_1000_steps(paper):
    env = CoverageEnv(paper, overrides=PAPER)
    n = 5
    assert env.possible_agents == [f"robot_{i}" for i in range(n)] and env.agents == []
    observations, infos = env.reset(seed=2)
    assert env.agents == env.possible_agents and env.agents is not env.possible_agents
    assert set(observations) == set(infos) == set(env.agents)
    assert all(info["seed"] == 2 for info in infos.values())
    d = len(env.fields)
    assert d == 11 + 16 + 2 * (n - 1)
    space = env.observation_space("robot_0")
    assert space.shape == (d,) and env.action_space("robot_3").shape == (2,)
    assert np.array_equal(env.action_space("robot_0").high, [2.0, 4.0])  # the Jackal's top
    e0, E0 = env.sim.e.copy(), env.sim.E
    totals = dict.fromkeys(env.agents, 0.0)
    rng = np.random.default_rng(0)
    steps = 0
    while env.agents:
        live = list(env.agents)
        observations, rewards, terminations, truncations, infos = env.step(
            random_actions(env, rng))
        steps += 1
        for part in (observations, rewards, terminations, truncations, infos):
            assert list(part) == live
        for a in live:
            o = observations[a]
            assert o.shape == (d,) and o.dtype == np.float64
            assert env.observation_space(a).contains(o), (steps, a)
            assert isinstance(rewards[a], float) and rewards[a] >= 0.0  # Q_i only grows
            assert type(terminations[a]) is bool and type(truncations[a]) is bool
            assert infos[a] == {}
            totals[a] += rewards[a]
        if steps < 1000:
            assert not any(terminations.values()) and not any(truncations.values())
    assert steps == 1000 and env.sim.steps == 1000
    assert all(truncations.values()) and not any(terminations.values())
    assert env.agents == []
    # "own": each robot's rewards add up to the decrease of its own error e_i.
    for i, a in enumerate(env.possible_agents):
        assert totals[a] == pytest.approx(e0[i] - env.sim.e[i], rel=1e-9)
    assert env.sim.E < E0
    with pytest.raises(RuntimeError, match="call reset"):
        env.step({})
    env.reset()
    assert env.agents == env.possible_agents and env.sim.steps == 0


def test_observation_layout_is_the_simulations_state(paper):
    env = CoverageEnv(paper, overrides=PAPER, neighbours=2)
    env.reset()
    rng = np.random.default_rng(4)
    for _ in range(30):
        observations, *_ = env.step(random_actions(env, rng))
    sim, fields = env.sim, env.fields
    assert fields == observation_fields(16, 2)
    x = np.array([observations[a] for a in env.possible_agents])
    col = {name: x[:, k] for k, name in enumerate(fields)}
    p = sim.poses
    assert np.array_equal(col["x"], p[:, 0]) and np.array_equal(col["y"], p[:, 1])
    assert np.allclose(col["cos_theta"], np.cos(p[:, 2]), rtol=0, atol=1e-15)
    assert np.allclose(col["sin_theta"], np.sin(p[:, 2]), rtol=0, atol=1e-15)
    assert np.array_equal(x[:, 4:6], sim.commands)
    assert np.array_equal(col["e"], sim.e) and np.all(col["E"] == sim.E)
    assert np.all(col["t_fraction"] == pytest.approx(0.3 / 10))
    assert np.array_equal(col["safety_modified"], sim.safety_modified.astype(float))
    rear = x[:, 11:27]
    assert np.array_equal(rear, np.nan_to_num(sim.rear_ranges, nan=6.0))
    for i in range(5):
        others = [j for j in range(5) if j != i]
        nearest = sorted(others, key=lambda j: (np.hypot(*(p[j, :2] - p[i, :2])), j))[:2]
        assert np.array_equal(x[i, 27:].reshape(2, 2), p[nearest, :2] - p[i, :2])
    assert np.array_equal(env.state(), x)


def test_same_seed_same_episode_another_seed_another(paper):
    def episode(env, seed, steps=150):
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(11)
        trace = [np.array(list(obs.values()))]
        for _ in range(steps):
            obs, rewards, *_ = env.step(random_actions(env, rng))
            trace += [np.array(list(obs.values())), np.array(list(rewards.values()))]
        return trace

    a, b = CoverageEnv(paper, overrides=PAPER), CoverageEnv(paper, overrides=PAPER)
    first = episode(a, 7)
    assert all(np.array_equal(x, y) for x, y in zip(first, episode(b, 7)))
    assert all(np.array_equal(x, y) for x, y in zip(first, episode(a, 7)))  # again, same env
    other = episode(b, 8)
    assert not np.array_equal(first[0], other[0])  # placement follows the seed
    # Unseeded resets go on from the last seed given, the same way each time.
    seeds = []
    for env in (a, b):
        env.reset(seed=3)
        seeds.append([env.reset()[1]["robot_0"]["seed"] for _ in range(2)])
    assert seeds[0] == seeds[1] and len(set(seeds[0])) == 2
    # The first unseeded reset is the scene's own seed.
    assert CoverageEnv(paper, overrides=PAPER).reset()[1]["robot_0"]["seed"] == 1


def test_covered_terminates_and_the_end_truncates(source_dir):
    small = source_dir / "tests" / "scenes" / "small.yaml"
    env = CoverageEnv(small, overrides={"stop_when_covered": True, "covered_threshold": 0.97},
                      reward="team")
    env.reset()
    E0, total, steps = env.sim.E, 0.0, 0
    while env.agents:
        _, rewards, terminations, truncations, _ = env.step({})  # the scene's controller
        assert len(set(rewards.values())) == 1  # "team": one reward for all
        total += rewards["robot_0"]
        steps += 1
    assert all(terminations.values()) and not any(truncations.values())
    assert env.sim.E <= 0.97 and steps < 500
    assert total == pytest.approx(E0 - env.sim.E, abs=1e-12)


def test_agents_left_out_follow_the_scenes_controller(paper):
    env = CoverageEnv(paper, overrides=PAPER)
    env.reset()
    env.step({"robot_3": (0.5, 0.2)})
    assert env.sim.modes[3] == "external"
    assert all(m != "external" for i, m in enumerate(env.sim.modes) if i != 3)
    assert np.array_equal(env.sim.wanted[3], [0.5, 0.2])
    env.step({})
    assert "external" not in env.sim.modes


def test_absurd_arguments_are_refused_with_their_name(paper, source_dir):
    env = CoverageEnv(paper, overrides=PAPER)
    with pytest.raises(RuntimeError, match="call reset"):
        env.step({})
    env.reset()
    with pytest.raises(KeyError, match="'robot_9' is no agent"):
        env.step({"robot_0": (0, 0), "robot_9": (0, 0)})
    with pytest.raises(TypeError, match="actions is a list"):
        env.step([(0, 0)] * 5)
    for bad in [(0.1, np.nan), (0.1,), "fast", None, (1, 2, 3)]:
        with pytest.raises((TypeError, ValueError), match=r"actions\['robot_1'\] = "):
            env.step({"robot_0": (0.1, 0.0), "robot_1": bad})
    assert env.sim.steps == 0  # nothing refused took a step
    with pytest.raises(KeyError, match="observation_space\\('robot_5'\\)"):
        env.observation_space("robot_5")
    with pytest.raises(KeyError, match="action_space\\(0\\)"):
        env.action_space(0)
    for kwargs, match in [({"reward": "mine"}, "reward = 'mine'"),
                          ({"neighbours": 5}, "neighbours = 5"),
                          ({"neighbours": True}, "neighbours = True"),
                          ({"u_max": float("nan")}, "u_max = nan"),
                          ({"omega_max": -1}, "omega_max = -1"),
                          ({"render_mode": "human"}, "render_mode = 'human'")]:
        with pytest.raises(ValueError, match=match):
            CoverageEnv(paper, overrides=PAPER, **kwargs)
    with pytest.raises(TypeError, match="unexpected keyword"):
        CoverageEnv(paper, rewards="own")
    ideal = kinematic_scene([(5, 5, 0), (9, 9, 0)])
    with pytest.raises(ValueError, match="u_max is needed"):
        CoverageEnv(ideal)
    assert CoverageEnv(ideal, u_max=1, omega_max=2).action_space("robot_1").high.tolist() == [1, 2]
    with pytest.raises(TypeError, match="pass the dict itself"):
        CoverageEnv(covsim.load_scene(ideal), u_max=1, omega_max=1)
    with pytest.raises(TypeError, match="scene = 3"):
        CoverageEnv(3)
    for seed in (-1, 1.5, "1", True, 2**64):
        with pytest.raises(ValueError, match="reset\\(seed\\)"):
            env.reset(seed=seed)
    with pytest.raises(ValueError, match="the only option is 'overrides'"):
        env.reset(options={"seeds": 3})


def test_a_scene_object_and_per_episode_overrides(paper):
    env = CoverageEnv(covsim.load_scene(paper, PAPER))
    env.reset(seed=5, options={"overrides": {"time.duration": 0.05}})
    assert env.sim.scene.seed == 5 and env.sim.scene.duration == 0.05
    steps = 0
    while env.agents:
        env.step({})
        steps += 1
    assert steps == 5
    env.reset(seed=5)
    assert env.sim.scene.duration == 10


def test_episodes_are_written_with_out(source_dir, tmp_path):
    env = CoverageEnv(source_dir / "tests" / "scenes" / "small.yaml",
                      overrides={"time.duration": 0.1, "outputs.plots": False},
                      out=tmp_path / "episodes")
    for seed in (1, 2):
        env.reset(seed=seed)
        while env.agents:
            env.step({"robot_0": (0.2, 0.0)})
    env.close()
    for k, seed in enumerate((1, 2)):
        summary = json.loads((tmp_path / "episodes" / f"episode_{k:04d}" / "summary.json")
                             .read_text())
        assert summary["status"] == "complete" and summary["steps"] == 10
        scene = (tmp_path / "episodes" / f"episode_{k:04d}" / "scene.yaml").read_text()
        assert f"\nseed: {seed}\n" in scene


def test_single_agent_wrapper(paper):
    team = CoverageGymEnv(paper, overrides=PAPER)
    obs, info = team.reset(seed=4)
    assert obs.shape == (5, len(team.env.fields)) and info == {"seed": 4}
    assert team.action_space.shape == (5, 2) and team.observation_space.contains(obs)
    per_robot = CoverageEnv(paper, overrides=PAPER)
    per_robot.reset(seed=4)
    rng = np.random.default_rng(3)
    for _ in range(20):
        action = rng.uniform(team.action_space.low, team.action_space.high)
        obs, reward, terminated, truncated, info = team.step(action)
        o, r, *_ = per_robot.step(dict(zip(per_robot.agents, action)))
        assert np.array_equal(obs, np.array(list(o.values())))
        assert reward == pytest.approx(sum(r.values()), rel=1e-12)
        assert terminated is False and truncated is False and info == {}
    with pytest.raises(ValueError, match=r"action has shape \(2,\); expected \(5, 2\)"):
        team.step([0.1, 0.0])
    with pytest.raises(TypeError, match=r"action = 'fast' is not numbers"):
        team.step("fast")
    with pytest.raises(ValueError, match=r"actions\['robot_4'\] = .* is not a finite"):
        team.step(np.vstack((np.zeros((4, 2)), [[np.inf, 0.0]])))

    one = CoverageGymEnv(paper, robot=2, overrides=PAPER)
    obs, _ = one.reset(seed=4)
    assert obs.shape == (len(one.env.fields),) and one.action_space.shape == (2,)
    per_robot.reset(seed=4)
    for _ in range(5):
        obs, reward, *_ = one.step([0.4, 0.1])
        o, r, *_ = per_robot.step({"robot_2": (0.4, 0.1)})
        assert np.array_equal(obs, o["robot_2"]) and reward == r["robot_2"]
    assert one.sim.modes[2] == "external" and one.sim.modes.count("external") == 1
    with pytest.raises(ValueError, match=r"action has shape \(1, 2\); expected \(2,\)"):
        one.step([[0.1, 0.0]])
    for robot in (5, -1, 1.0, True):
        with pytest.raises(ValueError, match=f"robot = {robot!r}"):
            CoverageGymEnv(paper, robot=robot, overrides=PAPER)


def test_box_samples_what_it_contains():
    rng = np.random.default_rng(0)
    box = Box(np.array([-1.0, 0.0, -np.inf, -np.inf]), np.array([1.0, np.inf, 2.0, np.inf]),
              (4,))
    samples = np.array([box.sample(rng) for _ in range(200)])
    assert samples.shape == (200, 4) and np.isfinite(samples).all()
    assert all(box.contains(s) for s in samples)
    assert samples[:, 0].min() < -0.5 and samples[:, 0].max() > 0.5
    assert not box.contains(np.array([0.0, 0.0, np.nan, 0.0]))
    assert not box.contains(np.array([2.0, 0.0, 0.0, 0.0]))
    assert not box.contains(np.zeros(3)) and not box.contains(np.zeros((1, 4)))
    assert not box.contains(np.array(["a", "b", "c", "d"]))
    box.seed(5)
    first = box.sample()
    box.seed(5)
    assert np.array_equal(first, box.sample())
    with pytest.raises(ValueError, match="no bounds"):
        Box([1.0], [0.0])
