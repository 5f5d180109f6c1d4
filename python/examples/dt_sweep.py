"""Sweep dt for one integrator and plot its error against time (docs/python.md).

    PYTHONPATH=build/python python3 python/examples/dt_sweep.py [INTEGRATOR] [--no-plot]

A mass on an undamped spring whose other end is pinned: x(t) = r + (x0 - r) cos(w t), w =
sqrt(k / m). Each dt runs the same scene (load_scene's dt and integrator replace the file's, as
`gust simulate --dt --integrator` do); the error is |x - x(t)| after every step. With
matplotlib it writes dt_sweep.png (error against time, one line a dt); without it prints the
table alone.
"""
import math
import os
import sys
import tempfile

import numpy as np

import gust

# %% The scene: particle 0 pinned at the origin, particle 1 on a spring of rest length 1 m.
K, M, X0, REST = 4.0, 1.0, 1.5, 1.0  # N/m, kg, m, m
OMEGA = math.sqrt(K / M)  # rad/s
SCENE = f"""
[simulation]
dt = 0.01
[[particles]]
position = [0.0, 0.0, 0.0]
pinned = true
[[particles]]
position = [{X0}, 0.0, 0.0]
mass = {M}
[[springs]]
a = 0
b = 1
stiffness = {K}
damping = 0.0
rest_length = {REST}
"""


def exact(t):
    return REST + (X0 - REST) * np.cos(OMEGA * t)


# %% One run: the error after every step.
def run(path, dt, integrator, duration):
    world = gust.load_scene(path, dt=dt, integrator=integrator).world(precision="double")
    times, errors = [], []
    for _ in range(round(duration / dt)):
        world.step()
        x = world.positions()[world.find(1), 0]
        times.append(world.time)
        errors.append(abs(x - exact(world.time)))
    return np.array(times), np.array(errors)


# %% The sweep: halving dt; the ratio of the largest errors shows the order (2^order).
def sweep(integrator="verlet", dts=(0.04, 0.02, 0.01, 0.005), duration=10.0):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "oscillator.toml")
        with open(path, "w") as f:
            f.write(SCENE)
        return {dt: run(path, dt, integrator, duration) for dt in dts}


def main(argv):
    integrator = next((a for a in argv if not a.startswith("-")), "verlet")
    results = sweep(integrator)
    print(f"{integrator}: dt, largest error over 10 s, ratio to the dt before")
    previous = None
    for dt, (_, errors) in results.items():
        worst = errors.max()
        ratio = f"{previous / worst:.2f}" if previous else ""
        print(f"{dt:8.4f} {worst:12.4e} {ratio}")
        previous = worst
    if "--no-plot" in argv:
        return results
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot (python3-matplotlib)")
        return results
    fig, ax = plt.subplots(figsize=(7, 4))
    for dt, (t, errors) in results.items():
        ax.semilogy(t, np.maximum(errors, 1e-16), label=f"dt = {dt} s")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("|x - x_exact| (m)")
    ax.set_title(f"{integrator}: error against time")
    ax.legend()
    fig.savefig("dt_sweep.png", dpi=120, bbox_inches="tight")
    print("wrote dt_sweep.png")
    return results


if __name__ == "__main__":
    main(sys.argv[1:])
