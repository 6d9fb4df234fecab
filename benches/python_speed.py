"""The Python module's speed beside the program's, in one script (ratios on
the same machine in the same minute):

- ``Simulation.advance`` against ``granular-gas bench`` on the same scene:
  the same gas (preset, N, seed), the same warm-up, the same stretch of
  simulated time, so the same collisions; the ratio of collision rates
  (goal: at least 0.95);
- copying the positions of 2^20 disks into a NumPy array (``sim.positions``;
  goal: under 10 ms), and the velocities.

    python3 benches/python_speed.py [PATH/TO/granular-gas]

Each measurement is the fastest of REPEATS, interleaved (bench, module,
bench, ...), so a disturbed run does not decide the ratio.
"""

import json
import os
import subprocess
import sys
import time

import granular_gas as gg

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PROGRAM = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target", "release", "granular-gas")
REPEATS = 3
COLLISIONS = 4_000_000
# bench's scenes: (name, preset, N, warm-up s); bench builds them from these
SCENES = [
    ("elastic-1089", "elastic", 1089, 0.0),
    ("elastic-102400", "elastic", 102_400, 0.0),
    ("fig1a", "fig1a", 11025, 2.0),
]


def bench(scene):
    out = subprocess.run(
        [PROGRAM, "bench", "--scene", scene, "--collisions", str(COLLISIONS), "--json"],
        capture_output=True, text=True, check=True,
    ).stdout
    return json.loads(out)[0]


def module(preset, n, warm_up, simulated_s):
    sim = gg.Simulation(preset=preset, n=n)
    sim.advance(warm_up)
    c0 = sim.collisions
    clock = time.perf_counter()
    sim.advance(simulated_s)
    wall = time.perf_counter() - clock
    return (sim.collisions - c0) / wall, sim.collisions - c0


print(f"{'scene':>16} {'bench coll/s':>14} {'advance coll/s':>15} {'ratio':>6}")
for name, preset, n, warm_up in SCENES:
    best_bench, best_module = 0.0, 0.0
    for _ in range(REPEATS):
        b = bench(name)
        best_bench = max(best_bench, b["collisions_per_s"])
        rate, collisions = module(preset, n, warm_up, b["simulated_s"])
        assert abs(collisions - b["collisions"]) <= 1, (collisions, b["collisions"])
        best_module = max(best_module, rate)
    print(f"{name:>16} {best_bench:14.4g} {best_module:15.4g} {best_module / best_bench:6.3f}")

sim = gg.Simulation(preset="elastic", n=1 << 20)
sim.advance(0.01)
for what in ("positions", "velocities"):
    times = []
    for _ in range(20):
        clock = time.perf_counter()
        getattr(sim, what)
        times.append(time.perf_counter() - clock)
    times.sort()
    print(f"sim.{what} of {sim.n} disks: {1e3 * times[0]:.2f} ms fastest, "
          f"{1e3 * times[len(times) // 2]:.2f} ms median of {len(times)}")
