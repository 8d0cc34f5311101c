"""Worlds and helpers the Python tests share."""

import atexit
import os
import shutil
import tempfile

SOURCE_DIR = os.environ.get("CMASIM_SOURCE_DIR",
                            os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))

# The C++ tests' small world (tests/engine/run_output_test.cpp), with its planner replaceable.
SMALL_WORLD = """\
name: small
seed: 11
duration: 3
arena: {size: [8, 6, 4]}
obstacles:
  - {shape: sphere, radius: 0.3, position: [4, 3, 2], velocity: [1, 0.5, 0]}
  - {shape: box, size: [0.5, 0.5, 0.5], position: [6, 2, 2], velocity: [-0.5, 0, 0.3]}
  - {random: {count: 5, shape: sphere, radius: [0.1, 0.2], speed: [0.5, 1.0]}}
communities:
  - {name: alpha, model: crazyflie2, count: 3, start: [1, 1, 1], spacing: 0.4, goal: [6, 4, 2]}
planner: PLANNER
record: {rate: 20}
"""

# The C++ tests' committed trajectory hash of SMALL_WORLD with the straight planner
# (tests/engine/run_output_test.cpp, TrajectoryHashMatchesTheCommittedValue).
COMMITTED_SMALL_HASH = "33236a5afa99464e648d66a300931f8fd3c8c51e5ee74653e949f15f56c07fa9"


def small_world(planner="{type: straight, rate: 48, vmax: 1.0}"):
    return SMALL_WORLD.replace("PLANNER", planner)


EXTERNAL = "{type: external, rate: 48, vmax: 1.0}"

# Drones that take hours to arrive (5.5 m at 1 mm/s): a run ends at its duration, not earlier.
SLOW = small_world("{type: straight, rate: 48, vmax: 0.001}")

# Two spheres 3 m apart closing at 2 m/s: one obstacle-obstacle contact at t = 1.5 s.
HEAD_ON = """\
name: head-on
duration: 2.5
arena: {size: [10, 6, 6]}
obstacles:
  - {shape: sphere, radius: 0.5, position: [3, 3, 3], velocity: [1, 0, 0]}
  - {shape: sphere, radius: 0.5, position: [7, 3, 3], velocity: [-1, 0, 0]}
"""


def scratch_dir(name):
    """A fresh directory, removed when the test process ends."""
    path = tempfile.mkdtemp(prefix=f"python-{name}-")
    atexit.register(shutil.rmtree, path, True)
    return path


def straight_planner(braking_distance=1.0):
    """The built-in `straight` planner (planner/src/straight_planner.cpp), operation for
    operation, so that its setpoints are bit-identical."""
    import numpy as np

    def plan(s):
        to_goal = s.goal - s.position
        distance = np.sqrt(to_goal[:, 0] * to_goal[:, 0] + to_goal[:, 1] * to_goal[:, 1]
                           + to_goal[:, 2] * to_goal[:, 2])
        hold = (distance <= s.tolerance * 0.2) | (distance == 0.0)
        speed = s.vmax * np.minimum(1.0, distance / braking_distance)
        with np.errstate(divide="ignore", invalid="ignore"):
            v = to_goal * (speed / distance)[:, None]
        v[hold] = 0.0
        return v

    return plan
