"""make bench: the Python module's speed on swarm-arena-v1 at 100 drones and 200 spheres.

  1. the C++ loop: Simulation.step(T), T ticks in one call;
  2. stepping from Python, one tick per call, reading the state after each tick (targets:
     >= 90 % of the C++ loop's steps per second);
  3. an external Python planner at 48 Hz (the straight planner in numpy, set_planner) against
     the built-in straight planner, both stepped by the C++ loop (budget: <= 20 % slower).

A shared machine adds noise that only ever slows a run: each variant runs REPEAT times,
alternating, and the fastest counts. Usage: PYTHONPATH=BUILD/python python3 python_bench.py
"""

import math
import os
import sys
import time

import numpy as np

import cmasim

REPEAT = int(os.environ.get("REPEAT", "5"))
TICKS = int(os.environ.get("TICKS", "1200"))  # 5 s simulated at 240 Hz


def swarm_arena(drones, spheres, duration, planner):
    """bench/swarm/swarm_scene.cpp's swarm_arena_yaml(), with the planner block replaceable."""
    columns = max(1, math.ceil(math.sqrt(drones)))
    spacing = min(1.0, 18.0 / columns)
    x0 = 10.0 - 0.5 * spacing * (columns - 1)
    text = (f"name: swarm-arena-v1\nseed: 1\nduration: {duration}\n"
            "physics: {rate: 240, gravity: [0, 0, -9.81]}\narena: {size: [20, 20, 10]}\n")
    text += (f"obstacles:\n  - {{random: {{count: {spheres}, shape: sphere, radius: [0.3, 0.3], "
             "speed: [1, 3], mass: 1}}\n")
    text += (f"communities:\n  - {{name: swarm, model: crazyflie2, count: {drones}, start: "
             f"[{x0}, {x0}, 5], spacing: {spacing}, goal: [{x0}, {x0}, 7], tolerance: 0.05}}\n")
    text += f"planner: {planner}\nrecord: {{rate: 60}}\n"
    return text


BUILTIN = "{type: straight, rate: 48, vmax: 0.15}"
EXTERNAL = "{type: external, rate: 48, vmax: 0.15}"


def straight(s):
    to_goal = s.goal - s.position
    distance = np.sqrt(np.einsum("nk,nk->n", to_goal, to_goal))
    speed = s.vmax * np.minimum(1.0, distance / 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        v = to_goal * (speed / distance)[:, None]
    v[distance <= s.tolerance * 0.2] = 0.0
    return v


def cpp_loop(world):
    sim = cmasim.Simulation(world)
    start = time.perf_counter()
    sim.step(TICKS)
    return TICKS / (time.perf_counter() - start)


def python_loop(world):
    sim = cmasim.Simulation(world)
    d, o = sim.drones, sim.obstacles
    seen = 0.0
    start = time.perf_counter()
    for _ in range(TICKS):
        sim.step()
        # Read the state: every view a controller would look at, one value each.
        seen += d.position[0, 2] + d.velocity[0, 2] + d.quaternion[0, 0] + o.position[0, 0]
    elapsed = time.perf_counter() - start
    assert math.isfinite(seen)
    return TICKS / elapsed


def external_loop(world):
    sim = cmasim.Simulation(world)
    sim.set_planner(straight)
    start = time.perf_counter()
    sim.step(TICKS)
    return TICKS / (time.perf_counter() - start)


def main():
    builtin = cmasim.load_world(swarm_arena(100, 200, 60, BUILTIN))
    external = cmasim.load_world(swarm_arena(100, 200, 60, EXTERNAL))
    runs = {"cpp": [], "python": [], "builtin": [], "external": []}
    for _ in range(REPEAT):
        runs["cpp"].append(cpp_loop(builtin))
        runs["python"].append(python_loop(builtin))
        runs["builtin"].append(cpp_loop(builtin))
        runs["external"].append(external_loop(external))
    best = {k: max(v) for k, v in runs.items()}
    cpp = max(best["cpp"], best["builtin"])  # the same measurement, taken twice as often
    print(f"== Python module, swarm-arena-v1 100x200 ({TICKS} ticks per run, best of {REPEAT} "
          "alternating runs)")
    print(f"C++ loop, sim.step({TICKS}):                 {cpp:9.1f} steps/s")
    ratio = best["python"] / cpp
    print(f"Python loop, sim.step() + state read per tick: {best['python']:9.1f} steps/s: "
          f"{100 * ratio:.1f} % of the C++ loop (target >= 90 %)")
    cost = 1.0 - best["external"] / cpp
    print(f"external Python planner at 48 Hz:              {best['external']:9.1f} steps/s: "
          f"{100 * cost:+.1f} % cost (budget <= 20 %)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
