"""The Python module's worlds against the gust executable: the same state hash, the same
positions and velocities bit for bit, the same events; snapshots; the runtime API; the GIL."""
import csv
import threading
import time

import numpy as np
import pytest

import gust
from conftest import run_gust, scene_path

FOUNTAIN = scene_path("assets", "scenes", "fountain.toml")
CLOTH = scene_path("assets", "scenes", "cloth.toml")


@pytest.mark.parametrize("precision", ["float", "double"])
@pytest.mark.parametrize("threads", [1, 2])
def test_state_hash_equals_the_clis(precision, threads):
    world = gust.load_scene(FOUNTAIN).world(precision=precision, threads=threads)
    world.step(240)
    cli = run_gust("simulate", FOUNTAIN, "--steps", 240, "--precision", precision, "--hash")
    assert f"0x{world.state_hash():016x}" == cli.stdout.strip()
    assert world.steps == 240
    assert world.time == 240 * world.dt


def read_dump(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


@pytest.mark.parametrize("precision,dtype", [("float", np.float32), ("double", np.float64)])
def test_positions_and_velocities_equal_the_clis_dump_bit_for_bit(tmp_path, precision, dtype):
    dump = tmp_path / "dump.csv"
    run_gust("simulate", FOUNTAIN, "--steps", 300, "--precision", precision, "--dump", dump)
    world = gust.load_scene(FOUNTAIN).world(precision=precision)
    world.step(300)
    positions, velocities, ids = world.positions(), world.velocities(), world.ids()
    assert positions.dtype == dtype and velocities.dtype == dtype
    assert positions.shape == (len(world), 3) and velocities.shape == (len(world), 3)
    assert ids.dtype == np.uint32 and ids.shape == (len(world),)
    rows = read_dump(dump)
    assert len(rows) == len(world) > 100
    order = np.argsort(ids, kind="stable")  # the dump is in id order, the arrays in storage order
    for row, slot in zip(rows, order):
        assert int(row["id"]) == ids[slot]
        assert world.find(int(row["id"])) == slot
        cli_x = np.array([float(row[k]) for k in ("x", "y", "z")], dtype=dtype)
        cli_v = np.array([float(row[k]) for k in ("vx", "vy", "vz")], dtype=dtype)
        assert np.array_equal(cli_x, positions[slot]), (row, positions[slot])
        assert np.array_equal(cli_v, velocities[slot]), (row, velocities[slot])


def test_events_match_the_clis(tmp_path):
    steps = 480  # 2 s: the jets' first drops reach the basin
    events_csv = tmp_path / "events.csv"
    run_gust("simulate", FOUNTAIN, "--steps", steps, "--events", events_csv)
    world = gust.load_scene(FOUNTAIN).world()
    mine = []
    for _ in range(steps):
        world.step()
        mine.extend(world.events())
    with open(events_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    kinds = {r["kind"] for r in rows}
    assert "birth" in kinds and "impact" in kinds, kinds
    assert len(mine) == len(rows)
    for e, r in zip(mine, rows):
        assert (e.step, e.kind, e.id, e.collider) == (int(r["step"]), r["kind"], int(r["id"]),
                                                      r["collider"])
        assert e.time == float(r["time"])
        assert e.position == tuple(float(r[k]) for k in ("x", "y", "z"))
        assert e.velocity == tuple(float(r[k]) for k in ("vx", "vy", "vz"))
        assert e.normal == tuple(float(r[k]) for k in ("nx", "ny", "nz"))


def test_a_world_without_events_records_none():
    world = gust.load_scene(FOUNTAIN).world(events=False)
    world.step(50)
    assert world.events() == []


def test_save_state_and_load_state_continue_bit_identically(tmp_path):
    scene = gust.load_scene(FOUNTAIN)
    a = scene.world(precision="float")
    a.step(120)
    state = a.save_state()
    assert isinstance(state, bytes) and len(state) > 0
    a.step(60)
    b = scene.world(precision="float")
    b.load_state(state)
    assert b.steps == 120
    b.step(60)
    assert b.state_hash() == a.state_hash()
    # The same bytes `gust simulate --save-state` writes.
    snapshot = tmp_path / "s.bin"
    run_gust("simulate", FOUNTAIN, "--steps", 120, "--precision", "float", "--save-state", snapshot)
    assert snapshot.read_bytes() == state


def test_the_runtime_api_drives_the_world():
    world = gust.load_scene(FOUNTAIN).world()
    world.step(10)
    n = len(world)
    pid = world.spawn((0.0, 3.0, 0.0), velocity=(1.0, 0.0, 0.0), mass=2.0)
    assert len(world) == n + 1
    slot = world.find(pid)
    assert slot == n and world.ids()[slot] == pid
    assert world.find(world.ids()[slot]) == slot  # numpy's integers are ids too
    assert tuple(world.positions()[slot]) == (0.0, 3.0, 0.0)
    assert world.kill(pid) is True
    assert world.kill(pid) is False
    world.step()
    assert world.find(pid) is None
    assert any(e.kind == "death" and e.id == pid for e in world.events())

    before = len(world)
    world.emit(0, 50)
    world.step()
    assert sum(1 for e in world.events() if e.kind == "birth" and e.source == 0) >= 50
    assert len(world) >= before + 50

    world.set_emitter_transform(0, (1.0, 0.5, 0.0), (0.0, 1.0, 0.0))
    world.set_emitter_active(1, False)
    wind = world.add_force("drag", coefficient=0.2)
    world.set_force(wind, "drag", coefficient=0.4)
    swirl = world.add_force("vortex", magnitude=2.0, axis=(0.0, 1.0, 0.0))
    world.remove_force(swirl)
    door = world.add_plane(point=(0.0, 0.0, 2.0), normal=(0.0, 0.0, -1.0), restitution=0.3)
    world.set_plane(door, point=(0.0, 0.0, 1.5), normal=(0.0, 0.0, -1.0), velocity=(0, 0, -0.1))
    world.step(20)
    world.remove_plane(door)
    world.step()
    assert np.all(np.isfinite(world.positions()))


def test_a_runtime_change_gives_the_same_bits_twice():
    def run():
        world = gust.load_scene(FOUNTAIN).world(precision="float")
        world.step(30)
        world.add_force("drag", coefficient=0.5)
        world.emit(2, 10)
        world.step(30)
        return world.state_hash()

    assert run() == run()


def test_step_releases_the_gil_and_a_world_in_use_refuses_other_threads():
    world = gust.load_scene(CLOTH).world()  # implicit Euler on 1 500 springs: slow steps
    started = time.perf_counter()
    world.step(20)
    per_step = (time.perf_counter() - started) / 20
    steps = max(40, int(0.6 / max(per_step, 1e-6)))
    errors = []
    thread = threading.Thread(target=lambda: world.step(steps))
    thread.start()
    # The world is marked in use for the whole of step(), so a refusal seen here means this
    # thread ran while the other was inside step(): with the GIL held throughout it could not.
    spins_while_stepping = 0
    refused = False
    while thread.is_alive():
        if refused:
            spins_while_stepping += 1
            continue
        try:
            world.positions()
        except RuntimeError as e:
            refused = "another thread" in str(e)
        except Exception as e:  # pragma: no cover
            errors.append(e)
    thread.join()
    assert not errors
    assert refused, "no call ran during the other thread's step(): it kept the GIL"
    assert spins_while_stepping > 1000, spins_while_stepping
    assert world.steps == 20 + steps
