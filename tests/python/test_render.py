"""gust.Renderer draws what `gust run` draws. Skipped (CTest: skipped, never passed) when the
module has no renderer or no EGL context can be made here."""
import numpy as np
import pytest

import gust
from conftest import run_gust, scene_path
from png_reader import read_png

SIZE = (160, 90)


def renderer_or_skip(scene):
    if not gust.has_renderer:
        pytest.skip("this gust module was built without the render library")
    try:
        return gust.Renderer(scene, size=SIZE, backend="egl")
    except gust.RenderError as e:
        pytest.skip(f"no EGL context here: {e}")


@pytest.mark.parametrize("path", [
    ("assets", "scenes", "cloth.toml"),        # particles, springs, a plane, "over" blending
    ("tests", "python", "scenes", "frame.toml"),  # colour by speed, additive, two planes
])
@pytest.mark.parametrize("precision", ["float", "double"])
def test_a_frame_equals_gust_runs_png(tmp_path, path, precision):
    path = scene_path(*path)
    scene = gust.load_scene(path)
    renderer = renderer_or_skip(scene)
    assert renderer.backend.startswith("egl")
    world = scene.world(precision=precision)
    frame = renderer.frame(world)
    assert frame.dtype == np.uint8 and frame.shape == (SIZE[1], SIZE[0], 4)
    out = tmp_path / "frames"
    run_gust("run", path, "--frames", 1, "--size", f"{SIZE[0]}x{SIZE[1]}", "--backend", "egl",
             "--precision", precision, "--out", out, "--quiet")
    expected = read_png(out / "frame_000000.png")
    assert expected.shape == frame.shape
    differ = np.argwhere(np.any(expected != frame, axis=2))
    assert len(differ) == 0, f"{len(differ)} pixels differ, the first at {differ[:3].tolist()}"
    assert len(np.unique(frame.reshape(-1, 4), axis=0)) > 3  # something was drawn


def test_a_frame_follows_the_world():
    scene = gust.load_scene(scene_path("assets", "scenes", "fountain.toml"))
    renderer = renderer_or_skip(scene)
    world = scene.world(precision="float")
    empty = renderer.frame(world)
    world.step(240)
    later = renderer.frame(world)
    assert np.count_nonzero(np.any(empty != later, axis=2)) > 50
    again = renderer.frame(world)
    assert np.array_equal(later, again)


def test_a_world_of_another_scene_is_refused():
    scene = gust.load_scene(scene_path("assets", "scenes", "fountain.toml"))
    renderer = renderer_or_skip(scene)
    other = gust.load_scene(scene_path("assets", "scenes", "fountain.toml")).world()
    with pytest.raises(ValueError, match="renderer's Scene"):
        renderer.frame(other)
