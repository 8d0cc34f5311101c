# A planner of your own: fly each drone to its goal, slowing near it and steering away from
# the nearest obstacle. The community's world file says `planner: {type: external}`.
import numpy as np

import cmasim

WORLD = """
name: my-planner
seed: 7
duration: 30
arena: {size: [12, 8, 4]}
obstacles:
  - {random: {count: 10, shape: sphere, radius: [0.3, 0.5], speed: [0.2, 0.5]}}
communities:
  - {name: mine, model: crazyflie2, count: 4, start: [1, 1, 1.5], spacing: 0.6,
     goal: [10, 6, 2], planner: {type: external, rate: 48, vmax: 1.5}}
"""


def my_planner(s):
    """s is a cmasim.Snapshot; returns one velocity setpoint [m/s] per member, (n, 3)."""
    to_goal = s.goal - s.position
    distance = np.linalg.norm(to_goal, axis=1, keepdims=True)
    v = to_goal / np.maximum(distance, 1e-9) * np.minimum(s.vmax, distance)
    if len(s.obstacles_position):
        away = s.position[:, None, :] - s.obstacles_position[None, :, :]
        gap = np.linalg.norm(away, axis=2) - s.obstacles_bounding_radius[None, :]
        k = np.argmin(gap, axis=1)
        rows = np.arange(len(k))
        push = away[rows, k] / np.linalg.norm(away[rows, k], axis=1, keepdims=True)
        v += push * (np.clip(1.0 - gap[rows, k], 0.0, 1.0) * s.vmax)[:, None]
    speed = np.linalg.norm(v, axis=1, keepdims=True)
    return v * np.minimum(1.0, s.vmax / np.maximum(speed, 1e-12))  # |v| <= vmax


summary = cmasim.run(WORLD, out="out/my-planner", force=True, planner=my_planner)
print(summary["communities"][0]["success"], summary["collisions"])
