"""Bad input is a Python exception with a clear message, never a crash."""
import pytest

import gust
from conftest import run_gust, scene_path

FOUNTAIN = scene_path("assets", "scenes", "fountain.toml")


def write(tmp_path, text, name="bad.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_a_scene_error_is_the_loaders_located_lines(tmp_path):
    path = write(tmp_path, "[simulation]\ndt = -1.0\nintegratr = \"rk4\"\n")
    with pytest.raises(gust.SceneError) as raised:
        gust.load_scene(path)
    lines = str(raised.value).splitlines()
    assert lines and all(f"{path}:" in line and ": error: " in line for line in lines), lines
    cli = run_gust("simulate", path, check=False)
    assert cli.returncode == 2
    assert lines == [l for l in cli.stderr.splitlines() if ": error: " in l]
    assert issubclass(gust.SceneError, ValueError)


def test_a_missing_file_is_a_scene_error(tmp_path):
    with pytest.raises(gust.SceneError, match=r"nope\.toml:1:1: error: "):
        gust.load_scene(tmp_path / "nope.toml")


def test_bad_overrides_raise():
    with pytest.raises(gust.SceneError, match="dt"):
        gust.load_scene(FOUNTAIN, dt=-0.1)
    with pytest.raises(ValueError, match="unknown integrator 'rk5'.*rk4"):
        gust.load_scene(FOUNTAIN, integrator="rk5")
    with pytest.raises(TypeError):
        gust.load_scene(42)


def test_bad_world_arguments_raise():
    scene = gust.load_scene(FOUNTAIN)
    with pytest.raises(ValueError, match="precision must be 'float' or 'double'"):
        scene.world(precision="half")
    with pytest.raises(ValueError, match="threads"):
        scene.world(threads=-1)
    with pytest.raises(TypeError, match="threads must be an int"):
        scene.world(threads="2")
    world = scene.world()
    with pytest.raises(ValueError, match="n must be a whole number"):
        world.step(-1)
    with pytest.raises(TypeError):
        world.step("ten")
    with pytest.raises(TypeError):
        world.step(1.5)


def test_bad_runtime_calls_raise_and_change_nothing():
    world = gust.load_scene(FOUNTAIN).world()
    world.step(5)
    before = world.state_hash()
    with pytest.raises(ValueError, match="unknown force type 'wind'.*drag"):
        world.add_force("wind", strength=1.0)
    with pytest.raises(ValueError, match="needs coefficient"):
        world.add_force("drag")
    with pytest.raises(ValueError, match="no field coeff .*coefficient"):
        world.add_force("drag", coefficient=0.1, coeff=2.0)
    with pytest.raises(ValueError, match="coefficient"):
        world.add_force("drag", coefficient=-1.0)
    with pytest.raises(TypeError, match="must be a number"):
        world.add_force("drag", coefficient="strong")
    with pytest.raises(IndexError):
        world.remove_force(99)
    with pytest.raises(IndexError):
        world.set_plane(42)
    with pytest.raises(ValueError, match="normal"):
        world.add_plane(normal=(0.0, 0.0, 0.0))
    with pytest.raises(IndexError):
        world.emit(17, 3)
    with pytest.raises(ValueError, match="count must be a whole number"):
        world.emit(0, -3)
    with pytest.raises(IndexError):
        world.set_emitter_transform(9, (0, 0, 0), (0, 1, 0))
    with pytest.raises(ValueError, match="position must be 3 numbers"):
        world.spawn((1.0, 2.0))
    with pytest.raises(TypeError, match="position must be 3 numbers"):
        world.spawn("abc")
    with pytest.raises(ValueError, match="mass"):
        world.spawn((0, 1, 0), mass=-1.0)
    with pytest.raises(ValueError, match="id must be a whole number"):
        world.kill(-4)
    with pytest.raises(ValueError, match="not a snapshot"):
        world.load_state(b"not a snapshot")
    with pytest.raises(ValueError, match="not a snapshot"):
        gust.load_scene(FOUNTAIN).world(precision="float").load_state(world.save_state())
    assert world.state_hash() == before


def test_bad_renderer_arguments_raise():
    scene = gust.load_scene(FOUNTAIN)
    for size in [(0, 10), (10,), "640x360", (1.5, 2), (20000, 10)]:
        with pytest.raises(ValueError, match="size must be"):
            gust.Renderer(scene, size=size)
    if gust.has_renderer:
        with pytest.raises(ValueError, match="backend"):
            gust.Renderer(scene, size=(8, 8), backend="vulkan")


def test_an_unstable_world_raises(tmp_path):
    path = write(tmp_path, """
[simulation]
dt = 0.5
integrator = "euler"
[[particles]]
position = [0.0, 0.0, 0.0]
pinned = true
[[particles]]
position = [1.0, 0.0, 0.0]
mass = 0.001
[[springs]]
a = 0
b = 1
stiffness = 1e6
rest_length = 0.5
""", "stiff.toml")
    scene = gust.load_scene(path)
    world = scene.world()
    with pytest.raises(gust.UnstableError, match="non-finite"):
        world.step(2000)
