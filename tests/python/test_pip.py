"""`pip install .` of the checkout (pyproject.toml, setup.py) into a fresh virtual environment
and into a user site, offline and reusing the ctest build through COVSIM_BUILD_DIR, so that it
takes seconds: the covsim imported is the installed copy, has the project's version, finds the
meshes inside itself and runs a scene; `pip wheel` makes a wheel of the module, its stubs and
the meshes; and a COVSIM_BUILD_DIR that is missing or not a covsim build of this checkout stops
pip with an error naming it."""

import importlib.util
import json
import os
import pathlib
import re
import subprocess
import sys
import sysconfig
import zipfile

import covsim
import pytest

# What makes the environment and its pip, and what `--no-build-isolation` builds with.
NEEDED = {"venv": "python3-venv", "ensurepip": "python3-venv", "pip": "python3-pip",
          "setuptools": "python3-setuptools", "wheel": "python3-wheel"}
MISSING = sorted({package for module, package in NEEDED.items()
                  if importlib.util.find_spec(module) is None})
pytestmark = pytest.mark.skipif(
    bool(MISSING), reason=f"pip install needs {', '.join(MISSING)} (scripts/setup.sh installs "
    f"them) for {sys.executable}")


def project_version(source_dir):
    text = (source_dir / "CMakeLists.txt").read_text(encoding="utf-8")
    return re.search(r"project\(covsim VERSION ([0-9.]+)", text).group(1)


def clean_env(**extra):
    """The environment without the build tree's package on the path, with `extra`."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "COVSIM_ASSET_PATH") and not k.startswith("PIP_")}
    env.update(extra)
    return env


def pip(python, *args, build_dir, **env):
    """python -m pip, offline, with no user configuration or cache; COVSIM_BUILD_DIR=build_dir."""
    env = clean_env(PIP_CONFIG_FILE=os.devnull, PIP_DISABLE_PIP_VERSION_CHECK="1",
                    COVSIM_BUILD_DIR=str(build_dir), **env)
    return subprocess.run([str(python), "-m", "pip", *args, "--no-build-isolation", "--no-index",
                           "--no-cache-dir"], env=env, capture_output=True, text=True)


SCRIPT = """\
import covsim, json, sys
s = covsim.load_scene(sys.argv[1], {'time.duration': 1})
sim = covsim.Simulation(s)
sim.run()
print(json.dumps({'file': covsim.__file__, 'version': covsim.__version__,
                  'assets': covsim._covsim.asset_search_path(), 'steps': sim.steps}))
"""


def installed(python, cwd, source_dir, **env):
    """What the package imported by `python` says of itself after a 1 s bare run of the paper
    scene, from a folder outside the checkout."""
    done = subprocess.run([str(python), "-c", SCRIPT,
                           str(source_dir / "scenes" / "panagou2015.yaml")],
                          env=clean_env(**env), cwd=cwd, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


@pytest.fixture(scope="module")
def build_dir():
    build = os.environ.get("COVSIM_BUILD_DIR")
    if not build:
        pytest.fail("COVSIM_BUILD_DIR is not set: run these tests through ctest -L python")
    return pathlib.Path(build)


@pytest.fixture(scope="module")
def venv_python(tmp_path_factory, build_dir):
    """A virtual environment that sees Debian's NumPy, with covsim pip-installed into it."""
    root = tmp_path_factory.mktemp("venv")
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(root)],
                   check=True)
    python = root / "bin" / "python"
    source = pathlib.Path(__file__).resolve().parents[2]
    done = pip(python, "install", str(source), build_dir=build_dir)
    assert done.returncode == 0, done.stdout + done.stderr
    return python


def test_venv_gets_the_installed_copy_with_its_version_and_meshes(venv_python, tmp_path,
                                                                   source_dir, covsim_binary):
    site = subprocess.run([str(venv_python), "-c",
                           "import sysconfig; print(sysconfig.get_paths()['platlib'])"],
                          capture_output=True, text=True, check=True).stdout.strip()
    assert pathlib.Path(site).is_relative_to(venv_python.parent.parent)
    package = pathlib.Path(site) / "covsim"
    got = installed(venv_python, tmp_path, source_dir)
    assert got["file"] == str(package / "__init__.py")
    assert got["assets"] == [str(package / "assets")]
    assert got["steps"] == 100
    version = project_version(source_dir)
    assert got["version"] == version == covsim.__version__
    assert subprocess.run([covsim_binary, "--version"], capture_output=True, text=True,
                          check=True).stdout.split()[:2] == ["covsim", version]
    assert (package / "__init__.pyi").is_file() and (package / "py.typed").is_file()


@pytest.mark.skipif(sys.prefix != sys.base_prefix, reason="a virtual environment has no user site")
def test_user_site_install(tmp_path, source_dir, build_dir):
    # PYTHONUSERBASE keeps it out of the real ~/.local; Debian's pip wants the PEP 668 override
    # for any install outside a virtual environment, a user one too.
    base = tmp_path / "userbase"
    done = pip(sys.executable, "install", "--user", str(source_dir), build_dir=build_dir,
               PYTHONUSERBASE=str(base), PIP_BREAK_SYSTEM_PACKAGES="1")
    assert done.returncode == 0, done.stdout + done.stderr
    got = installed(sys.executable, tmp_path, source_dir, PYTHONUSERBASE=str(base))
    assert pathlib.Path(got["file"]).is_relative_to(base)
    assert got["assets"] == [str(pathlib.Path(got["file"]).parent / "assets")]
    assert got["steps"] == 100


def test_wheel_holds_the_module_stubs_and_meshes(venv_python, tmp_path, source_dir, build_dir):
    done = pip(venv_python, "wheel", "--no-deps", "--wheel-dir", str(tmp_path), str(source_dir),
               build_dir=build_dir)
    assert done.returncode == 0, done.stdout + done.stderr
    wheels = list(tmp_path.glob("*.whl"))
    version = project_version(source_dir)
    assert [w.name.split("-")[:2] for w in wheels] == [["covsim", version]]
    with zipfile.ZipFile(wheels[0]) as wheel:
        names = set(wheel.namelist())
        metadata = wheel.read(f"covsim-{version}.dist-info/METADATA").decode()
    meshes = {f"covsim/assets/{p.name}" for p in (source_dir / "assets").iterdir()}
    module = "covsim/_covsim" + sysconfig.get_config_var("EXT_SUFFIX")
    assert {module, "covsim/__init__.py", "covsim/__init__.pyi", "covsim/py.typed"} <= names
    assert {"covsim/assets/robot.obj", "covsim/assets/cylinder.obj"} <= meshes <= names
    assert f"\nVersion: {version}\n" in metadata and "\nRequires-Dist: numpy\n" in metadata


@pytest.mark.parametrize("folder, cache, says", [
    (None, None, "does not exist"),
    ("empty", None, "is not a CMake build folder (no CMakeCache.txt)"),
    ("other", "CMAKE_PROJECT_NAME:STATIC=other\n", "is a CMake build of other, not of covsim"),
    ("elsewhere", "CMAKE_PROJECT_NAME:STATIC=covsim\nCMAKE_HOME_DIRECTORY:INTERNAL=/elsewhere\n",
     "builds the covsim sources in /elsewhere, not this checkout"),
    ("no_module", "CMAKE_PROJECT_NAME:STATIC=covsim\nCMAKE_HOME_DIRECTORY:INTERNAL={source}\n",
     "does not build the Python module"),
])
def test_wrong_build_dir_is_refused_by_name(venv_python, tmp_path, source_dir, folder, cache,
                                            says):
    build = tmp_path / (folder or "missing")
    if folder:
        build.mkdir()
    if cache:
        (build / "CMakeCache.txt").write_text(cache.format(source=source_dir))
    done = pip(venv_python, "wheel", "--no-deps", "--wheel-dir", str(tmp_path / "wheels"),
               str(source_dir), build_dir=build)
    assert done.returncode != 0
    assert f"COVSIM_BUILD_DIR={build} {says}" in done.stdout + done.stderr
    assert build.exists() == bool(folder)
    assert not (tmp_path / "wheels").exists() or not list((tmp_path / "wheels").iterdir())


def test_build_for_another_python_version_is_refused(venv_python, tmp_path, source_dir):
    # A build configured for Python 3.9: its module would install and then fail to import.
    # CMAKE_COMMAND true stands in for its (up to date) build.
    build = tmp_path / "py39"
    package = build / "python" / "covsim"
    package.mkdir(parents=True)
    (package / "_covsim.cpython-39-x86_64-linux-gnu.so").write_bytes(b"")
    (build / "CMakeCache.txt").write_text(
        f"CMAKE_PROJECT_NAME:STATIC=covsim\nCMAKE_HOME_DIRECTORY:INTERNAL={source_dir}\n"
        f"CMAKE_COMMAND:INTERNAL=true\nCOVSIM_PYTHON_DIR:INTERNAL={build / 'python'}\n"
        "COVSIM_PYTHON_EXECUTABLE:INTERNAL=/usr/bin/python3.9\n")
    done = pip(venv_python, "wheel", "--no-deps", "--wheel-dir", str(tmp_path / "wheels"),
               str(source_dir), build_dir=build)
    assert done.returncode != 0
    suffix = sysconfig.get_config_var("EXT_SUFFIX")
    assert (f"COVSIM_BUILD_DIR={build} builds the module for /usr/bin/python3.9 "
            f"(_covsim.cpython-39-x86_64-linux-gnu.so in {package}), not for "
            f"{venv_python} (_covsim{suffix})") in done.stdout + done.stderr
