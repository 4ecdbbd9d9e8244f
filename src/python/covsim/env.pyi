"""Type stubs of covsim.env; the docstrings are the module's (help(covsim.env.CoverageEnv)).
tests/python/test_stubs.py checks that they name what the module defines, with its parameters."""

import os
from typing import Any, Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import Scene, Simulation

__all__ = ["Box", "CoverageEnv", "CoverageGymEnv", "REWARDS", "observation_fields"]

REWARDS: tuple[str, ...]

class Box:
    low: NDArray[np.float64]
    high: NDArray[np.float64]
    shape: tuple[int, ...]
    dtype: np.dtype[Any]
    np_random: np.random.Generator
    def __init__(
        self,
        low: ArrayLike,
        high: ArrayLike,
        shape: Sequence[int] | None = None,
        dtype: Any = ...,
        seed: int | None = None,
    ) -> None: ...
    def seed(self, seed: int | None = None) -> None: ...
    def sample(self, rng: np.random.Generator | None = None) -> NDArray[np.float64]: ...
    def contains(self, x: ArrayLike) -> bool: ...
    def __contains__(self, x: ArrayLike) -> bool: ...
    def __eq__(self, other: object) -> bool: ...

def observation_fields(rear_rays: int, neighbours: int) -> list[str]: ...

_Observations = dict[str, NDArray[np.float64]]

class CoverageEnv:
    metadata: dict[str, Any]
    reward: str
    neighbours: int
    u_max: float
    omega_max: float
    render_mode: str | None
    possible_agents: list[str]
    agents: list[str]
    fields: list[str]
    sim: Simulation | None
    episode_seed: int | None
    def __init__(
        self,
        scene: Scene | str | os.PathLike[str] | Mapping[str, Any],
        *,
        overrides: Mapping[str, Any] | Sequence[str] | str | None = None,
        reward: str = "own",
        neighbours: int | None = None,
        u_max: float | None = None,
        omega_max: float | None = None,
        threads: int = 1,
        out: str | os.PathLike[str] | None = None,
        render_mode: str | None = None,
    ) -> None: ...
    @property
    def num_agents(self) -> int: ...
    @property
    def max_num_agents(self) -> int: ...
    def observation_space(self, agent: str) -> Any: ...
    def action_space(self, agent: str) -> Any: ...
    def reset(
        self, seed: int | None = None, options: Mapping[str, Any] | None = None
    ) -> tuple[_Observations, dict[str, dict[str, Any]]]: ...
    def step(
        self, actions: Mapping[str, ArrayLike]
    ) -> tuple[
        _Observations,
        dict[str, float],
        dict[str, bool],
        dict[str, bool],
        dict[str, dict[str, Any]],
    ]: ...
    def render(self) -> NDArray[np.uint8] | None: ...
    def close(self) -> None: ...
    def state(self) -> NDArray[np.float64]: ...

class CoverageGymEnv:
    metadata: dict[str, Any]
    env: CoverageEnv
    robot: int | None
    render_mode: str | None
    observation_space: Any
    action_space: Any
    def __init__(
        self,
        scene: Scene | str | os.PathLike[str] | Mapping[str, Any],
        *,
        robot: int | None = None,
        **opts: Any,
    ) -> None: ...
    @property
    def sim(self) -> Simulation | None: ...
    def reset(
        self, *, seed: int | None = None, options: Mapping[str, Any] | None = None
    ) -> tuple[NDArray[np.float64], dict[str, Any]]: ...
    def step(
        self, action: ArrayLike
    ) -> tuple[NDArray[np.float64], float, bool, bool, dict[str, Any]]: ...
    def render(self) -> NDArray[np.uint8] | None: ...
    def close(self) -> None: ...
