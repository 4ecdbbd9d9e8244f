"""pip's build of the covsim package (pyproject.toml holds its metadata): the compiled module
comes from the project's CMake, built for the interpreter that runs pip (sys.executable), and
goes into the wheel with the package's Python files, its type stubs and the meshes (assets/,
as covsim/assets).

Without COVSIM_BUILD_DIR, pip configures a Release build of its own in
build/pip/temp.<platform>/cmake and builds the module's target there (again on the next pip
install: only what changed). COVSIM_BUILD_DIR=<folder> builds the target in that configured
covsim build of this checkout instead (build/release, build/ci: seconds when it is up to
date). CMAKE_BUILD_PARALLEL_LEVEL sets the compile jobs (default 2). docs/python.md.
"""

import os
import pathlib
import re
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py
from setuptools.errors import SetupError

ROOT = pathlib.Path(__file__).resolve().parent
# setuptools' own folders (build/lib.*, build/temp.*, covsim.egg-info), inside the build/ that
# git ignores rather than beside the sources; egg_info wants its folder to exist.
PIP_BUILD = ROOT / "build" / "pip"
PIP_BUILD.mkdir(parents=True, exist_ok=True)


def project_version():
    """CMakeLists.txt's project(covsim VERSION ...): the one version, the module's too."""
    cmakelists = ROOT / "CMakeLists.txt"
    found = re.search(r"project\(\s*covsim\s+VERSION\s+([0-9][0-9.]*)",
                      cmakelists.read_text(encoding="utf-8"))
    if not found:
        raise SetupError(f"{cmakelists} has no project(covsim VERSION x.y.z) to take the "
                         "package's version from")
    return found.group(1)


def cmake_cache(build_dir):
    """build_dir's CMakeCache.txt as {name: value}."""
    entries = {}
    text = (build_dir / "CMakeCache.txt").read_text(encoding="utf-8", errors="replace")
    for line in text.splitlines():
        entry = re.match(r"([A-Za-z_][^:=]*):[A-Z]+=(.*)", line)
        if entry:
            entries[entry.group(1)] = entry.group(2)
    return entries


def run_cmake(args, what):
    try:
        result = subprocess.run(args)
    except FileNotFoundError:
        raise SetupError(f"{args[0]} not found: covsim's module is built with CMake "
                         "(Debian: cmake; scripts/setup.sh installs it)") from None
    if result.returncode != 0:
        raise SetupError(f"{what} failed (exit status {result.returncode}): {' '.join(args)}; "
                         "its output is above (pip shows it with -v)")


class CMakeExtension(Extension):
    """The compiled module: no sources of setuptools' own, CMake's target covsim_python."""

    def __init__(self, name):
        super().__init__(name, sources=[])


class BuildWithCMake(build_ext):
    def run(self):
        if self.inplace:
            raise SetupError(
                "an editable install (pip install -e) would copy the module into "
                "src/python/covsim, where it goes stale when the C++ changes: use the build "
                "tree, PYTHONPATH=build/<preset>/python (docs/python.md)")
        for ext in self.extensions:
            module = self.build_module()
            target = pathlib.Path(self.get_ext_fullpath(ext.name))
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(module, target)

    def build_module(self):
        """Builds covsim_python and returns the module it made for this interpreter."""
        reused = os.environ.get("COVSIM_BUILD_DIR")
        if reused:
            build_dir, cache = self.checked_build_dir(reused)
            what = f"COVSIM_BUILD_DIR={reused}"
            cmake = cache.get("CMAKE_COMMAND", "cmake")
        else:
            build_dir = pathlib.Path(self.build_temp).resolve() / "cmake"
            what = f"pip's own build in {build_dir}"
            cmake = shutil.which("cmake") or "cmake"
            run_cmake([cmake, "-S", str(ROOT), "-B", str(build_dir), "-DCOVSIM_PYTHON=ON",
                       f"-DPython3_EXECUTABLE={sys.executable}", "-DCMAKE_BUILD_TYPE=Release",
                       "-DBUILD_TESTING=OFF"], f"configuring {what}")
            cache = cmake_cache(build_dir)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or "2"
        run_cmake([cmake, "--build", str(build_dir), "--target", "covsim_python", "--parallel",
                   jobs], f"building {what}")
        # Named for the interpreter it was built for (_covsim.cpython-311-x86_64-linux-gnu.so):
        # another Python version's module would install but fail to import.
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        package = pathlib.Path(cache["COVSIM_PYTHON_DIR"]) / "covsim"
        module = package / f"_covsim{suffix}"
        if not module.is_file():
            built = ", ".join(sorted(p.name for p in package.glob("_covsim*"))) or "nothing"
            raise SetupError(
                f"{what} builds the module for {cache.get('COVSIM_PYTHON_EXECUTABLE')} "
                f"({built} in {package}), not for {sys.executable} (_covsim{suffix}): "
                f"reconfigure it with -DPython3_EXECUTABLE={sys.executable}, or unset "
                "COVSIM_BUILD_DIR")
        return module

    @staticmethod
    def checked_build_dir(value):
        """COVSIM_BUILD_DIR as a configured covsim build of this checkout with the module."""
        build_dir = pathlib.Path(value).resolve()
        named = f"COVSIM_BUILD_DIR={value}"
        if value != str(build_dir):
            named += f" ({build_dir})"
        advice = ("set it to a configured covsim build folder of this checkout "
                  "(cmake --preset release makes build/release), or unset it to let pip "
                  "build in build/pip")
        if not build_dir.exists():
            raise SetupError(f"{named} does not exist: {advice}")
        if not (build_dir / "CMakeCache.txt").is_file():
            raise SetupError(f"{named} is not a CMake build folder (no CMakeCache.txt): {advice}")
        cache = cmake_cache(build_dir)
        project = cache.get("CMAKE_PROJECT_NAME")
        if project != "covsim":
            raise SetupError(f"{named} is a CMake build of {project or 'an unnamed project'}, "
                             f"not of covsim: {advice}")
        source = cache.get("CMAKE_HOME_DIRECTORY", "")
        if not source or pathlib.Path(source).resolve() != ROOT:
            raise SetupError(f"{named} builds the covsim sources in {source}, not this checkout "
                             f"({ROOT}): the package would hold the other one's module; {advice}")
        if "COVSIM_PYTHON_DIR" not in cache:
            raise SetupError(
                f"{named} does not build the Python module (COVSIM_PYTHON=OFF, a sanitized "
                "build, or python3-dev, python3-numpy or pybind11-dev were missing when it was "
                "configured): reconfigure it with -DCOVSIM_PYTHON=ON, or unset COVSIM_BUILD_DIR")
        return build_dir, cache


class BuildPyWithAssets(build_py):
    """The package's Python files, then the meshes inside it: covsim/__init__.py finds them
    in covsim/assets, wherever pip puts the package."""

    def run(self):
        super().run()
        assets = pathlib.Path(self.build_lib) / "covsim" / "assets"
        # A mesh removed from assets/ must not stay in the package from an earlier build.
        shutil.rmtree(assets, ignore_errors=True)
        shutil.copytree(ROOT / "assets", assets)


setup(
    version=project_version(),
    ext_modules=[CMakeExtension("covsim._covsim")],
    cmdclass={"build_ext": BuildWithCMake, "build_py": BuildPyWithAssets},
    options={"build": {"build_base": str(PIP_BUILD)}, "egg_info": {"egg_base": str(PIP_BUILD)}},
)
