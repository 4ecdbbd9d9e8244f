"""Coverage as a multi-agent environment, in the PettingZoo parallel style, and a single-agent
Gymnasium-style wrapper of it. Neither PettingZoo nor Gymnasium is needed; with Gymnasium
importable the spaces are gymnasium.spaces.Box and CoverageGymEnv is a gymnasium.Env.

    from covsim.env import CoverageEnv
    env = CoverageEnv("scenes/panagou2015.yaml", overrides={"time.duration": 60})
    observations, infos = env.reset(seed=3)
    while env.agents:
        actions = {a: env.action_space(a).sample() for a in env.agents}
        observations, rewards, terminations, truncations, infos = env.step(actions)

Each step drives the robots through Simulation.set_commands and Simulation.step: an action is
a robot's nominal (u, omega), which goes through the same safety layer, limits and world as a
controller's command; a robot whose agent has no action this step follows the scene's
controller. The observation layout, the rewards and the episode's end are in docs/python.md
("Environments").
"""

import math
import numbers
import os

import numpy as np

from . import Scene, Simulation, _override_texts, load_scene

try:
    import gymnasium
    from gymnasium.spaces import Box as _GymBox
except ImportError:
    gymnasium = None
    _GymBox = None

__all__ = ["Box", "CoverageEnv", "CoverageGymEnv", "REWARDS", "observation_fields"]

#: reward= choices: "own", the decrease of the robot's own coverage error e_i over the step
#: (m^2, what its own sensing added); "team", the decrease of the global error E over the step
#: (the fraction of D newly covered), the same for every robot.
REWARDS = ("own", "team")


class Box:
    """The space of float arrays of `shape` between `low` and `high` (elementwise, inclusive;
    infinite bounds allowed): what gymnasium.spaces.Box describes, for when Gymnasium is not
    installed."""

    def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
        self.dtype = np.dtype(dtype)
        if shape is None:
            shape = np.broadcast(np.asarray(low), np.asarray(high)).shape
        self.shape = tuple(int(s) for s in shape)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        if np.isnan(self.low).any() or np.isnan(self.high).any() or (self.low > self.high).any():
            raise ValueError(f"Box: low {self.low} and high {self.high} are no bounds "
                             "(NaN, or low above high)")
        self.np_random = np.random.default_rng(seed)

    def seed(self, seed=None):
        """Seeds the generator that sample() uses without an rng."""
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def sample(self, rng=None):
        """A random element: uniform where both bounds are finite, low + exponential or
        high - exponential where one is, normal where none is (as gymnasium's Box). rng: a
        numpy Generator (default: this space's own, seed())."""
        rng = self.np_random if rng is None else rng
        low, high = self.low, self.high
        both = np.isfinite(low) & np.isfinite(high)
        x = rng.normal(size=self.shape)
        x = np.where(both, rng.uniform(np.where(both, low, 0.0), np.where(both, high, 1.0)), x)
        below = np.isfinite(low) & ~np.isfinite(high)
        above = ~np.isfinite(low) & np.isfinite(high)
        x = np.where(below, np.where(below, low, 0.0) + rng.exponential(size=self.shape), x)
        x = np.where(above, np.where(above, high, 0.0) - rng.exponential(size=self.shape), x)
        return x.astype(self.dtype)

    def contains(self, x):
        """Whether x has this shape, holds numbers that this dtype holds exactly, and lies
        within the bounds (NaN lies nowhere)."""
        a = np.asarray(x)
        if a.shape != self.shape or not np.can_cast(a.dtype, self.dtype):
            return False
        return bool(np.all(a >= self.low) and np.all(a <= self.high))

    __contains__ = contains

    def __eq__(self, other):
        return (isinstance(other, Box) and self.shape == other.shape
                and self.dtype == other.dtype and np.array_equal(self.low, other.low)
                and np.array_equal(self.high, other.high))

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


def _box(low, high, shape):
    if _GymBox is not None:
        return _GymBox(low=low, high=high, shape=shape, dtype=np.float64)
    return Box(low, high, shape, np.float64)


# Where e_i and E are in an observation (observation_fields).
E_I, E_ALL = 6, 7


def observation_fields(rear_rays, neighbours):
    """The names of an agent's observation entries, in order (docs/python.md)."""
    names = ["x", "y", "cos_theta", "sin_theta", "u", "omega", "e", "E", "t_fraction",
             "safety_modified", "deadlock"]
    names += [f"rear_{k}" for k in range(rear_rays)]
    for k in range(neighbours):
        names += [f"neighbour_{k}_dx", f"neighbour_{k}_dy"]
    return names


def _positive(name, value):
    if (isinstance(value, bool) or not isinstance(value, numbers.Real)
            or not math.isfinite(value) or value <= 0):
        raise ValueError(f"CoverageEnv: {name} = {value!r} is not a positive finite number")
    return float(value)


class CoverageEnv:
    """PettingZoo-style parallel environment: one agent per robot, "robot_0", "robot_1", ...

    CoverageEnv(scene, *, overrides=None, reward="own", neighbours=None, u_max=None,
                omega_max=None, threads=1, out=None, render_mode=None)

    scene: a scene file's path, a dict of a scene, or a covsim.Scene loaded from a file
    (reset(seed) loads it again with seed overridden, so that placement follows the seed).
    overrides: as load_scene's. reward: "own" or "team" (REWARDS). neighbours: how many of
    the nearest other robots each observation holds (default: all of them). u_max, omega_max:
    the action space's bounds (default: Scene.command_bounds, which the ideal profile without
    limits lacks; actions outside them are not clipped, the drive and the scene's limits act
    on them as on any controller's). out: a folder; each episode is then a run folder
    out/episode_NNNN written as `covsim run` writes one. render_mode: None or "rgb_array"
    (render() returns Simulation.render_overview()).
    """

    metadata = {"name": "covsim_coverage_v0", "render_modes": ["rgb_array"],
                "is_parallelizable": True}

    def __init__(self, scene, *, overrides=None, reward="own", neighbours=None, u_max=None,
                 omega_max=None, threads=1, out=None, render_mode=None):
        self._source, self._overrides = self._scene_source(scene, overrides)
        first = self._load(None)
        self._scenes = {first.seed: first}
        self._default_seed = first.seed
        if reward not in REWARDS:
            raise ValueError(f"CoverageEnv: reward = {reward!r} is not one of {REWARDS}")
        self.reward = reward
        n = first.robot_count
        if neighbours is None:
            neighbours = n - 1
        if (isinstance(neighbours, bool) or not isinstance(neighbours, numbers.Integral)
                or not 0 <= neighbours <= n - 1):
            raise ValueError(f"CoverageEnv: neighbours = {neighbours!r} is not a count of "
                             f"other robots, 0 to {n - 1}")
        self.neighbours = int(neighbours)
        bounds = first.command_bounds
        for name, given, bound in (("u_max", u_max, bounds[0]), ("omega_max", omega_max,
                                                                  bounds[1])):
            if given is None and bound is None:
                raise ValueError(f"CoverageEnv: {name} is needed: nothing in scene "
                                 f"{first.name!r} bounds it (the ideal profile without "
                                 "limits)")
        self.u_max = _positive("u_max", bounds[0] if u_max is None else u_max)
        self.omega_max = _positive("omega_max", bounds[1] if omega_max is None else omega_max)
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"CoverageEnv: render_mode = {render_mode!r} is not None or "
                             "'rgb_array'")
        self.render_mode = render_mode
        self._threads = threads
        self._out = None if out is None else os.fspath(out)
        self._episodes = 0
        self.possible_agents = [f"robot_{i}" for i in range(n)]
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self.agents = []
        self.fields = observation_fields(first.rear_rays, self.neighbours)
        low, high = self._observation_bounds(first)
        self._observation_space = _box(low, high, (len(self.fields),))
        self._action_space = _box(np.array([-self.u_max, -self.omega_max]),
                                  np.array([self.u_max, self.omega_max]), (2,))
        self.sim = None
        self.episode_seed = None
        self._rng = None

    # The scene as something reset(seed) can load again with another seed.
    @staticmethod
    def _scene_source(scene, overrides):
        if isinstance(scene, Scene):
            if scene.source == "<dict>":
                raise TypeError("CoverageEnv: a covsim.Scene made from a dict cannot be "
                                "loaded again with another seed; pass the dict itself")
            given = list(scene.overrides)
            extra = _override_texts(overrides)
            return scene.source, given + extra
        if isinstance(scene, (dict, str, os.PathLike)):
            return scene, overrides
        raise TypeError(f"CoverageEnv: scene = {scene!r} is not a scene file's path, a dict "
                        "or a covsim.Scene")

    def _load(self, seed):
        overrides = self._overrides
        if seed is not None:
            texts = _override_texts(overrides)
            overrides = texts + [f"seed={seed}"]
        return load_scene(self._source, overrides)

    def _observation_bounds(self, scene):
        inf = np.inf
        low = [-inf, -inf, -1.0, -1.0, -inf, -inf, 0.0, 0.0, 0.0, 0.0, 0.0]
        high = [inf, inf, 1.0, 1.0, inf, inf, inf, 1.0, 1.0, 1.0, 1.0]
        low += [0.0] * scene.rear_rays
        high += [scene.sensing_range] * scene.rear_rays
        low += [-inf] * (2 * self.neighbours)
        high += [inf] * (2 * self.neighbours)
        return np.array(low), np.array(high)

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    def _agent(self, agent, what):
        if agent not in self._index:
            raise KeyError(f"{what}({agent!r}): no such agent; the agents are "
                           f"{self.possible_agents[0]!r} to {self.possible_agents[-1]!r}")

    def observation_space(self, agent):
        """The Box of an agent's observations: shape (len(fields),), float64."""
        self._agent(agent, "observation_space")
        return self._observation_space

    def action_space(self, agent):
        """The Box of an agent's actions: (u, omega), within +-(u_max, omega_max)."""
        self._agent(agent, "action_space")
        return self._action_space

    def reset(self, seed=None, options=None):
        """A fresh Simulation of the scene with seed `seed` (the scene's own seed the first
        time without one; later, the next of a generator seeded by the last seed given).
        options: None, or {"overrides": {...}} for this episode only. Returns (observations,
        infos); each info holds the episode's "seed"."""
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, numbers.Integral)
                                 or not 0 <= seed < 2**63):
            raise ValueError(f"reset(seed): seed = {seed!r} is not an integer in 0 to 2**63 - 1")
        extra = None
        if options is not None:
            if not isinstance(options, dict) or set(options) - {"overrides"}:
                raise ValueError(f"reset(options): options = {options!r}; the only option is "
                                 "'overrides'")
            extra = options.get("overrides")
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        elif self._rng is None:
            self._rng = np.random.default_rng(self._default_seed)
            seed = self._default_seed
        else:
            seed = int(self._rng.integers(2**63))
        self.close()
        if extra:
            base = _override_texts(self._overrides)
            texts = base + _override_texts(extra) + [f"seed={seed}"]
            scene = load_scene(self._source, texts)
        else:
            scene = self._scenes.get(seed)
            if scene is None:
                scene = self._load(seed)
                self._scenes = {seed: scene}
        out = None
        if self._out is not None:
            out = os.path.join(self._out, f"episode_{self._episodes:04d}")
        self._episodes += 1
        self.sim = Simulation(scene, threads=self._threads, out=out, overwrite=True,
                              dense_own_maps=False)
        self.episode_seed = seed
        self._covered = scene.covered_threshold if scene.stop_when_covered else -1.0
        self.agents = list(self.possible_agents)
        x = self._observe()
        # As lists: the observations handed out are views of x, which their user may change.
        self._e, self._E = x[:, E_I].tolist(), float(x[0, E_ALL])
        return dict(zip(self.agents, x)), {a: {"seed": seed} for a in self.agents}

    def _observe(self):
        # (n, len(fields)); in C++, as the NumPy of it would cost more than the step.
        return self.sim._env_observations(self.neighbours)

    def _commands(self, actions):
        if not self.agents:
            raise RuntimeError("step(): the episode is over (or not begun); call reset()")
        if not isinstance(actions, dict):
            raise TypeError(f"step(actions): actions is a {type(actions).__name__}, not a dict "
                            "of agent -> (u, omega)")
        index = self._index
        try:
            ids = [index[a] for a in actions]
        except KeyError:
            unknown = [a for a in actions if a not in index]
            raise KeyError(f"step(actions): {unknown[0]!r} is no agent; the agents are "
                           f"{self.possible_agents[0]!r} to {self.possible_agents[-1]!r}") from None
        try:
            self.sim.set_commands(ids, list(actions.values()))
        except (TypeError, ValueError) as e:
            for a, v in actions.items():
                try:
                    x = np.asarray(v)
                    good = (x.shape == (2,) and x.dtype.kind in "iuf"
                            and bool(np.isfinite(x).all()))
                except (TypeError, ValueError):
                    good = False
                if not good:
                    raise type(e)(f"step(actions): actions[{a!r}] = {v!r} is not a finite "
                                  "(u, omega)") from e
            raise

    def _advance(self, actions):
        # One step: (observations (n, d), rewards (a list of n floats), terminated, truncated).
        # Lists, not arrays, for so few numbers: a step's NumPy calls add up.
        self._commands(actions)
        running = self.sim.step()
        x = self._observe()
        e, E = x[:, E_I].tolist(), float(x[0, E_ALL])
        if self.reward == "own":
            rewards = [before - now for before, now in zip(self._e, e)]
        else:
            rewards = [self._E - E] * len(e)
        self._e, self._E = e, E
        if running:
            return x, rewards, False, False
        covered = E <= self._covered
        return x, rewards, covered, not covered

    def step(self, actions):
        """Takes one step with the agents' actions (agents left out follow the scene's
        controller). Returns (observations, rewards, terminations, truncations, infos); the
        step that ends the episode empties `agents`."""
        observations, rewards, terminated, truncated = self._advance(actions)
        agents = self.agents
        if terminated or truncated:
            self.agents = []
        return (dict(zip(agents, observations)), dict(zip(agents, rewards)),
                dict.fromkeys(agents, terminated), dict.fromkeys(agents, truncated),
                {a: {} for a in agents})

    def render(self):
        """render_mode "rgb_array": the top-down view, (H, W, 3) uint8; else None."""
        if self.render_mode != "rgb_array" or self.sim is None:
            return None
        return self.sim.render_overview()

    def close(self):
        """Closes the episode's simulation (writes its folder with `out`)."""
        if self.sim is not None:
            self.sim.close()

    def state(self):
        """The whole team's observations, (n, len(fields)), as PettingZoo's state()."""
        if self.sim is None:
            raise RuntimeError("state(): call reset() first")
        return self._observe()


_GymBase = gymnasium.Env if gymnasium is not None else object


class CoverageGymEnv(_GymBase):
    """One agent for the whole team (robot=None: actions (n, 2), observations (n, d), the
    reward the robots' sum for reward="own", E's decrease for "team"), or for one robot
    (robot=i: actions (2,), observations (d,), its reward; the other robots follow the scene's
    controller). The rest as CoverageEnv. reset(seed, options) -> (observation, info);
    step(action) -> (observation, reward, terminated, truncated, info)."""

    metadata = CoverageEnv.metadata

    def __init__(self, scene, *, robot=None, **opts):
        self.env = CoverageEnv(scene, **opts)
        n = self.env.max_num_agents
        if robot is not None and (isinstance(robot, bool) or not isinstance(robot, numbers.Integral)
                                  or not 0 <= robot < n):
            raise ValueError(f"CoverageGymEnv: robot = {robot!r} is no robot of the scene "
                             f"(0 to {n - 1}, or None for all)")
        self.robot = None if robot is None else int(robot)
        self.render_mode = self.env.render_mode
        obs = self.env._observation_space
        act = self.env._action_space
        if self.robot is None:
            self.observation_space = _box(np.tile(obs.low, (n, 1)), np.tile(obs.high, (n, 1)),
                                          (n, obs.shape[0]))
            self.action_space = _box(np.tile(act.low, (n, 1)), np.tile(act.high, (n, 1)), (n, 2))
        else:
            self.observation_space, self.action_space = obs, act
        self._ids = list(range(n)) if self.robot is None else [self.robot]

    @property
    def sim(self):
        return self.env.sim

    def reset(self, *, seed=None, options=None):
        if gymnasium is not None:
            super().reset(seed=seed)
        self.env.reset(seed=seed, options=options)
        return self._pick(self.env._observe()), {"seed": self.env.episode_seed}

    def _pick(self, observations):
        return observations if self.robot is None else observations[self.robot]

    def step(self, action):
        env = self.env
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError) as e:
            raise TypeError(f"step(action): action = {action!r} is not numbers ({e}); expected "
                            f"{self.action_space.shape} [u, omega]") from e
        if a.shape != self.action_space.shape:
            raise ValueError(f"step(action): action has shape {a.shape}; expected "
                             f"{self.action_space.shape} [u, omega]")
        rows = a.reshape(len(self._ids), 2)
        actions = {env.possible_agents[i]: rows[j] for j, i in enumerate(self._ids)}
        observations, rewards, terminated, truncated = env._advance(actions)
        if terminated or truncated:
            env.agents = []
        if self.robot is not None:
            reward = rewards[self.robot]
        elif env.reward == "own":
            reward = math.fsum(rewards)
        else:
            reward = rewards[0]
        return self._pick(observations), reward, terminated, truncated, {}

    def render(self):
        return self.env.render()

    def close(self):
        self.env.close()
