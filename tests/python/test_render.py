"""Rendering from Python: a robot's camera and the overview as NumPy images (Mesa's llvmpipe
where there is no GPU)."""

import covsim
import numpy as np


def small_scene(source_dir):
    return covsim.load_scene(source_dir / "tests" / "scenes" / "small_obstacle.yaml",
                             {"render.camera.width": 160, "render.camera.height": 120,
                              "render.overview_size.width": 200,
                              "render.overview_size.height": 200})


def test_camera_and_overview_images(source_dir):
    scene = small_scene(source_dir)
    sim = covsim.Simulation(scene)
    sim.step(20)
    cam = sim.render_camera(0)
    assert cam.shape == (120, 160, 3) and cam.dtype == np.uint8
    assert cam.std() > 5.0, "a camera image of one colour"
    over = sim.render_overview()
    assert over.shape == (200, 200, 3) and over.dtype == np.uint8
    assert over.std() > 5.0, "an overview of one colour"
    # The overview shows the global map: after more steps, more of it is covered.
    sim.step(100)
    assert not np.array_equal(sim.render_overview(), over)
    assert not np.array_equal(sim.render_camera(0), cam)


def test_a_run_draws_on_its_frames_renderer_as_a_bare_simulation_draws(source_dir, tmp_path):
    # With out= and frames on, render_camera draws on the renderer the run's frames use (one
    # EGL context); what it draws is what a bare simulation draws in the same state.
    scene = small_scene(source_dir)
    bare = covsim.Simulation(scene)
    bare.step(30)
    with covsim.Simulation(scene, out=tmp_path / "run", render=True) as run:
        run.step(30)
        assert np.array_equal(run.render_camera(1), bare.render_camera(1))
        assert np.array_equal(run.render_overview(), bare.render_overview())
