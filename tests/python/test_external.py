"""planner: {type: external}: setpoints and planners from Python, their checks and failures."""

import os
import traceback
import unittest

import numpy as np

import cmasim
from helpers import COMMITTED_SMALL_HASH, EXTERNAL, scratch_dir, small_world, straight_planner


class StraightInPython(unittest.TestCase):
    """The built-in straight planner written in Python gives the bit-identical trajectory."""

    def test_run_hash_equals_the_built_in_planners(self):
        builtin = cmasim.run(small_world(), out=scratch_dir("builtin"))
        self.assertEqual(builtin["trajectory_sha256"], COMMITTED_SMALL_HASH)
        python = cmasim.run(small_world(EXTERNAL), out=scratch_dir("python"),
                            planner=straight_planner())
        self.assertTrue(python["complete"])
        self.assertEqual(python["communities"][0]["planner"], "external")
        self.assertEqual(python["trajectory_sha256"], builtin["trajectory_sha256"])
        self.assertEqual(python["obstacles_sha256"], builtin["obstacles_sha256"])

    def test_stepped_simulation_equals_the_built_in_planners(self):
        a = cmasim.Simulation(cmasim.load_world(small_world()))
        b = cmasim.Simulation(cmasim.load_world(small_world(EXTERNAL)))
        calls = []
        plan = straight_planner()

        def counted(s):
            calls.append(s.t)
            return plan(s)

        b.set_planner(counted)
        while not a.done:
            a.step(7)
            b.step(7)
            np.testing.assert_array_equal(a.drones.position, b.drones.position)
            np.testing.assert_array_equal(a.drones.status, b.drones.status)
        self.assertTrue(b.done)
        self.assertEqual(len(calls), 3 * 48)  # 48 Hz for 3 s
        self.assertEqual(calls[1], 5 / 240)   # planner ticks at 0, 5, 10, ... of 240 Hz

    def test_set_setpoints_at_each_planner_tick_equals_the_callback(self):
        a = cmasim.Simulation(cmasim.load_world(small_world()))
        b = cmasim.Simulation(cmasim.load_world(small_world(EXTERNAL)))
        goal = b.drones.goal
        while not a.done:
            if b.next_plan_tick("alpha") == b.tick:
                # What the snapshot would hold: the state after the last tick.
                to_goal = goal - b.drones.position
                d = np.sqrt(to_goal[:, 0] * to_goal[:, 0] + to_goal[:, 1] * to_goal[:, 1]
                            + to_goal[:, 2] * to_goal[:, 2])
                v = to_goal * (np.minimum(1.0, d / 1.0) / d)[:, None]
                v[d <= 0.25 * 0.2] = 0.0
                b.set_setpoints("alpha", v)
            a.step()
            b.step()
        np.testing.assert_array_equal(a.drones.position, b.drones.position)


class Snapshots(unittest.TestCase):
    def test_what_a_planner_sees(self):
        sim = cmasim.Simulation(cmasim.load_world(small_world(EXTERNAL)))
        seen = {}

        def plan(s):
            if not seen:
                seen.update(t=s.t, dt=s.dt, vmax=s.vmax, tol=s.tolerance, name=s.community_name,
                            members=s.members.copy(), p=s.position.copy(), goal=s.goal.copy(),
                            obstacles=s.obstacles_position.shape, q=s.obstacles_quaternion.copy(),
                            arena=s.arena_max, shape=s.obstacles_shape.copy(),
                            writeable=s.position.flags.writeable)
            return np.zeros((3, 3))

        sim.set_planner(plan, community="alpha")
        sim.step()
        self.assertEqual(seen["t"], 0.0)
        self.assertEqual(seen["dt"], 1 / 48)
        self.assertEqual((seen["vmax"], seen["tol"], seen["name"]), (1.0, 0.25, "alpha"))
        np.testing.assert_array_equal(seen["members"], [0, 1, 2])
        np.testing.assert_allclose(seen["p"][0], [1, 1, 1], atol=1e-9)
        np.testing.assert_array_equal(seen["goal"][0], [6, 4, 2])
        self.assertEqual(seen["obstacles"], (7, 3))
        np.testing.assert_allclose(seen["q"][:, 0], 1.0)  # unrotated obstacles, w first
        self.assertEqual(seen["arena"], (8.0, 6.0, 4.0))
        self.assertEqual(list(seen["shape"][:2]), [0, 1])  # sphere, box
        self.assertFalse(seen["writeable"])

    def test_members_hold_their_setpoints_between_planner_ticks(self):
        sim = cmasim.Simulation(cmasim.load_world(small_world(EXTERNAL)))
        sim.set_setpoints(0, np.tile([0.5, 0.0, 0.0], (3, 1)))
        sim.step(240)
        np.testing.assert_array_equal(sim.drones.setpoint, np.tile([0.5, 0, 0], (3, 1)))
        self.assertGreater(sim.drones.velocity[0, 0], 0.4)

    def test_without_setpoints_members_hover(self):
        sim = cmasim.Simulation(cmasim.load_world(small_world(EXTERNAL)))
        sim.step(240)
        np.testing.assert_allclose(sim.drones.position[0], [1, 1, 1], atol=0.02)


class Limits(unittest.TestCase):
    def setUp(self):
        self.sim = cmasim.Simulation(cmasim.load_world(small_world(EXTERNAL)))

    def test_set_setpoints_checks_everything(self):
        good = np.zeros((3, 3))
        self.sim.set_setpoints("alpha", good)
        bad = good.copy()
        bad[1, 2] = np.nan
        with self.assertRaisesRegex(ValueError, r"member 1 \(drone 1\).*not finite"):
            self.sim.set_setpoints("alpha", bad)
        fast = good.copy()
        fast[2] = [0.8, 0.8, 0.0]
        with self.assertRaisesRegex(ValueError, r"member 2.*exceeds the planner's vmax 1 m/s"):
            self.sim.set_setpoints(0, fast)
        with self.assertRaisesRegex(ValueError, r"shape \(3, 3\)"):
            self.sim.set_setpoints(0, np.zeros((2, 3)))
        with self.assertRaises(KeyError):
            self.sim.set_setpoints("beta", good)
        with self.assertRaises(IndexError):
            self.sim.set_setpoints(4, good)
        # Nothing was changed by the refused calls.
        self.sim.step()
        np.testing.assert_array_equal(self.sim.drones.setpoint, good)

    def test_a_builtin_community_takes_no_setpoints(self):
        sim = cmasim.Simulation(cmasim.load_world(small_world()))
        with self.assertRaisesRegex(ValueError, "built-in planner"):
            sim.set_setpoints(0, np.zeros((3, 3)))
        with self.assertRaisesRegex(ValueError, "no community with planner: {type: external}"):
            sim.set_planner(lambda s: np.zeros((3, 3)))

    def test_a_nan_setpoint_from_a_planner_raises_and_nothing_crashes(self):
        self.sim.set_planner(lambda s: np.full((3, 3), np.nan))
        with self.assertRaisesRegex(ValueError, "not finite"):
            self.sim.step()
        self.assertEqual(self.sim.tick, 0)  # the step stopped before anything moved
        self.sim.set_planner(lambda s: np.zeros((3, 3)))
        self.assertEqual(self.sim.step(10), 10)

    def test_a_wrong_shape_from_a_planner_raises(self):
        self.sim.set_planner(lambda s: np.zeros(3))
        with self.assertRaisesRegex(ValueError, r"must return an array of shape \(3, 3\)"):
            self.sim.step()
        self.sim.set_planner(lambda s: "fast")
        with self.assertRaisesRegex(ValueError, r"must return an array of shape"):
            self.sim.step()

    def test_not_callable(self):
        with self.assertRaises(TypeError):
            self.sim.set_planner(42)


class Exceptions(unittest.TestCase):
    def test_an_exception_in_a_planner_propagates_with_its_traceback(self):
        sim = cmasim.Simulation(cmasim.load_world(small_world(EXTERNAL)))

        def broken_planner(s):
            if s.t > 0.5:
                raise ZeroDivisionError("my planner broke")
            return np.zeros((3, 3))

        sim.set_planner(broken_planner)
        # Caught by hand: assertRaises drops the traceback.
        try:
            sim.step(1000)
            self.fail("no exception")
        except ZeroDivisionError as e:
            frames = traceback.extract_tb(e.__traceback__)
        self.assertEqual(frames[-1].name, "broken_planner")
        self.assertIn("raise ZeroDivisionError", frames[-1].line)
        self.assertEqual(frames[0].name, "test_an_exception_in_a_planner_propagates_with_its_"
                         "traceback")
        # Planner ticks are every 5 physics ticks; the first after 0.5 s is tick 125, and the
        # step that raised left the state at its start.
        self.assertEqual(sim.tick, 125)
        self.assertEqual(sim.t, 125 / 240)

    def test_an_exception_in_a_run_keeps_the_rows_and_an_incomplete_summary(self):
        out = scratch_dir("raise")

        def broken(s):
            if s.t > 1.0:
                raise RuntimeError("stop here")
            return np.zeros((3, 3))

        with self.assertRaisesRegex(RuntimeError, "stop here"):
            cmasim.run(small_world(EXTERNAL), out=out, planner=broken)
        import json
        with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
            summary = json.load(f)
        self.assertFalse(summary["complete"])
        self.assertEqual(summary["outcome"], "interrupted")
        self.assertIn("stop here", summary["failure"])
        self.assertTrue(os.path.exists(os.path.join(out, "trajectory.csv")))
        self.assertFalse(os.path.exists(os.path.join(out, "trajectory.csv.partial")))

    def test_run_needs_a_planner_for_an_external_world(self):
        with self.assertRaisesRegex(ValueError, "pass planner="):
            cmasim.run(small_world(EXTERNAL), out=scratch_dir("noplanner"))
        with self.assertRaisesRegex(ValueError, "no community with planner"):
            cmasim.run(small_world(), out=scratch_dir("noext"), planner=straight_planner())


if __name__ == "__main__":
    unittest.main()
