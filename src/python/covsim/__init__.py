"""covsim from Python: load a scene, step a simulation, read its state and maps as NumPy
arrays, drive robots with a Python controller, and write run folders as `covsim run` does.

    import covsim
    scene = covsim.load_scene("scenes/panagou2015.yaml", {"time.duration": 20})
    with covsim.Simulation(scene, out="output/py_run") as sim:
        sim.run()
    print(sim.summary()["coverage"])

In the build tree: PYTHONPATH=build/<dir>/python python3 -c "import covsim"; installed with
`pip install .` from a checkout (docs/python.md). Type stubs: __init__.pyi.
"""

import json
import os
import sys

from . import _covsim
from ._covsim import ControllerError, Observation, Scene, __version__

__all__ = ["load_scene", "Simulation", "Scene", "Observation", "ControllerError"]


def _add_assets():
    # pip installs the assets inside the package (covsim/assets); the build tree holds
    # <build>/assets beside <build>/python/covsim; cmake --install holds
    # <prefix>/share/covsim/assets above <prefix>/lib/python3/dist-packages/covsim.
    here = os.path.dirname(os.path.abspath(__file__))
    if os.path.isfile(os.path.join(here, "assets", "robot.obj")):
        _covsim.add_asset_folder(os.path.join(here, "assets"))
        return
    up = here
    for _ in range(6):
        up = os.path.dirname(up)
        for candidate in (os.path.join(up, "assets"),
                          os.path.join(up, "share", "covsim", "assets")):
            if os.path.isfile(os.path.join(candidate, "robot.obj")):
                _covsim.add_asset_folder(candidate)
                return


_add_assets()


def _yaml_value(value):
    # JSON is YAML: numbers, lists and maps as JSON; strings as they are (the scene reader
    # parses them as YAML scalars, as for --set).
    if isinstance(value, str):
        return value
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, float):
        return repr(value)
    return json.dumps(value)


def _override_texts(overrides):
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{key}={_yaml_value(value)}" for key, value in overrides.items()]
    if isinstance(overrides, str):
        return [overrides]
    return [str(o) for o in overrides]


def load_scene(scene, overrides=None):
    """Loads and validates a scene.

    scene: a path to a scene file, or a dict of its contents (as the YAML would hold them).
    overrides: {"sensing.range": 5, "time.duration": 20} or ["sensing.range=5", ...], as
    `covsim run --set`.
    Raises ValueError naming the file (or "<dict>"), the field and the reason.
    """
    texts = _override_texts(overrides)
    if isinstance(scene, dict):
        return _covsim.load_scene_text(json.dumps(scene), "<dict>", texts)
    return _covsim.load_scene_file(os.fspath(scene), texts)


class Simulation(_covsim.Simulation):
    """A run of a scene, step by step.

    Simulation(scene, *, threads=1, out=None, overwrite=False, render=False, device=None,
               dense_own_maps=True, quiet=True)

    scene: a covsim.Scene, or a path or dict for load_scene. Without `out`, a bare
    simulation. With `out` (a folder), the run writes what `covsim run --out OUT` writes
    (render=False is --no-render), put in place by close(), by the end of a `with` block, or
    when the run reaches the scene's end; an exception inside the `with` block writes the
    folder with status failed, a KeyboardInterrupt or SystemExit (there or from a
    controller's command()) with status interrupted; a run never closed leaves nothing under
    its folder's name. A folder that holds something other than a covsim run (or an earlier
    run, without overwrite) raises FileExistsError.

    step() returns False once the scene's end is reached (t >= duration, or D covered with
    stop_when_covered), bare or not; then a bare simulation takes no more steps and a run
    with `out` is closed. quiet=True prints nothing (errors raise, warnings are in
    summary.json); quiet=False prints what `covsim run` prints, progress included.
    """

    def __init__(self, scene, *, threads=1, out=None, overwrite=False, render=False,
                 device=None, dense_own_maps=True, quiet=True):
        if not isinstance(scene, Scene):
            scene = load_scene(scene)
        super().__init__(scene, threads=threads, out=None if out is None else os.fspath(out),
                         overwrite=overwrite, render=render, device=device,
                         dense_own_maps=dense_own_maps, quiet=quiet,
                         command_line=[sys.executable] + list(sys.argv))

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if exc_type is None:
            self.close()
        elif not self.closed:
            # KeyboardInterrupt and SystemExit are no failure of the run: they stop it, as
            # SIGINT stops `covsim run`.
            if issubclass(exc_type, Exception):
                self._abort(f"python: {exc_type.__name__}: {exc}")
            else:
                self._interrupt(exc_type.__name__)
        return False

    def summary(self):
        """The run's summary.json as a dict (after close(); None for a bare simulation)."""
        if self.out is None:
            return None
        if not self.closed:
            raise RuntimeError(f"the run into {self.out} is not closed yet: call close()")
        with open(os.path.join(self.out, "summary.json"), encoding="utf-8") as f:
            return json.load(f)

    def __repr__(self):
        where = f", out={self.out!r}" if self.out else ""
        return (f"<covsim.Simulation of {self.scene.name!r}: t = {self.t:g} s, "
                f"E = {self.E:.4g}{where}>")
