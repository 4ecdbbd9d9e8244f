"""`cmake --install` into a scratch prefix: the installed package imports from its site
folder alone and finds the installed assets (the meshes a scene loads), without the build
tree or COVSIM_ASSET_PATH."""

import os
import pathlib
import subprocess
import sys

import pytest


def test_installed_package_finds_its_assets(tmp_path, source_dir):
    build = os.environ.get("COVSIM_BUILD_DIR")
    if not build:
        pytest.fail("COVSIM_BUILD_DIR is not set: run these tests through ctest -L python")
    prefix = tmp_path / "prefix"
    cmake = os.environ.get("CMAKE_COMMAND", "cmake")
    subprocess.run([cmake, "--install", build, "--prefix", str(prefix)], check=True,
                   stdout=subprocess.DEVNULL)
    sites = list(prefix.glob("lib*/**/covsim/__init__.py"))
    assert len(sites) == 1, sites
    site = sites[0].parent.parent
    # A type checker finds the stubs only beside the code, under the py.typed marker.
    assert (site / "covsim" / "__init__.pyi").is_file()
    assert (site / "covsim" / "py.typed").is_file()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "COVSIM_ASSET_PATH")}
    env["PYTHONPATH"] = str(site)
    script = (
        "import covsim, covsim.env, sys\n"
        "print(covsim.__file__)\n"
        "print(covsim._covsim.asset_search_path())\n"
        f"s = covsim.load_scene({str(source_dir / 'scenes' / 'panagou2015.yaml')!r}, "
        "{'time.duration': 0.2})\n"
        "sim = covsim.Simulation(s)\n"
        "sim.run()\n"
        "print(sim.steps)\n")
    out = subprocess.run([sys.executable, "-c", script], env=env, cwd=tmp_path, check=True,
                         capture_output=True, text=True).stdout.splitlines()
    assert pathlib.Path(out[0]).is_relative_to(prefix)
    assert out[1] == str([str(prefix / "share" / "covsim" / "assets")])
    assert out[2] == "20"
