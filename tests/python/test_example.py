"""The example of docs/python.md runs, and its dt sweep shows velocity Verlet's second order."""
import os
import runpy

from conftest import SOURCE_DIR


def test_the_dt_sweep_example_shows_second_order():
    example = runpy.run_path(os.path.join(SOURCE_DIR, "python", "examples", "dt_sweep.py"))
    results = example["main"](["verlet", "--no-plot"])
    worst = [errors.max() for _, errors in results.values()]
    for coarse, fine in zip(worst, worst[1:]):
        assert 3.5 < coarse / fine < 4.5, worst  # halving dt quarters the error
