"""cmasim.Simulation: stepping, the state views, contacts, the GIL."""

import threading
import time
import unittest

import numpy as np

import cmasim
from helpers import HEAD_ON, SLOW, small_world


class Stepping(unittest.TestCase):
    def test_time_ticks_and_done(self):
        sim = cmasim.Simulation(cmasim.load_world(small_world()))
        self.assertEqual((sim.t, sim.tick, sim.done, sim.status), (0.0, 0, False, "running"))
        self.assertEqual(sim.step(), 1)
        self.assertEqual(sim.step(23), 23)
        self.assertEqual(sim.tick, 24)
        self.assertEqual(sim.t, 24 / 240)
        ran = sim.step(10**6)  # stops at the end: 3 s at 240 Hz
        self.assertEqual(sim.tick, 720)
        self.assertEqual(ran, 720 - 24)
        self.assertTrue(sim.done)
        self.assertEqual(sim.status, "finished")
        with self.assertRaises(RuntimeError):
            sim.step()
        with self.assertRaises(ValueError):
            cmasim.Simulation(cmasim.load_world(small_world())).step(-1)

    def test_same_world_same_trajectory(self):
        a = cmasim.Simulation(cmasim.load_world(small_world()))
        b = cmasim.Simulation(cmasim.load_world(small_world()))
        a.step(200)
        for _ in range(200):
            b.step()
        np.testing.assert_array_equal(a.drones.position, b.drones.position)
        np.testing.assert_array_equal(a.obstacles.quaternion, b.obstacles.quaternion)


class Views(unittest.TestCase):
    def setUp(self):
        self.sim = cmasim.Simulation(cmasim.load_world(small_world()))

    def test_shapes_and_dtypes(self):
        d, o = self.sim.drones, self.sim.obstacles
        for name, shape, dtype in [("position", (3, 3), np.float64),
                                   ("quaternion", (3, 4), np.float64),
                                   ("velocity", (3, 3), np.float64),
                                   ("body_rates", (3, 3), np.float64),
                                   ("rotor_speed", (3, 4), np.float64),
                                   ("setpoint", (3, 3), np.float64),
                                   ("status", (3,), np.uint8),
                                   ("reached", (3,), np.bool_),
                                   ("disarmed", (3,), np.bool_),
                                   ("community", (3,), np.int32),
                                   ("goal", (3, 3), np.float64)]:
            a = getattr(d, name)
            self.assertEqual((a.shape, a.dtype), (shape, np.dtype(dtype)), name)
        for name, shape in [("position", (7, 3)), ("quaternion", (7, 4)), ("velocity", (7, 3)),
                            ("angular_velocity", (7, 3))]:
            self.assertEqual(getattr(o, name).shape, shape, name)

    def test_initial_values(self):
        d = self.sim.drones
        # Members on a 0.4 m grid from (1, 1, 1), hovering level: quaternion (w, x, y, z).
        np.testing.assert_allclose(d.position[0], [1, 1, 1], atol=1e-9)
        np.testing.assert_allclose(d.quaternion, np.tile([1.0, 0, 0, 0], (3, 1)), atol=1e-12)
        self.assertTrue(np.all(d.rotor_speed > 0))
        np.testing.assert_array_equal(d.goal[0], [6, 4, 2])
        np.testing.assert_allclose(self.sim.obstacles.velocity[0], [1, 0.5, 0])

    def test_views_are_read_only(self):
        for a in (self.sim.drones.position, self.sim.drones.quaternion,
                  self.sim.obstacles.velocity, self.sim.drones.status):
            with self.assertRaises(ValueError):
                a[0] = 0
            with self.assertRaises(ValueError):
                a.flags.writeable = True

    def test_views_are_the_simulators_memory_and_follow_the_steps(self):
        p = self.sim.drones.position
        self.assertIs(p, self.sim.drones.position)  # the same array, not a copy per access
        self.assertFalse(p.flags.owndata)
        self.assertEqual(p.strides[1], 8)
        before = p.copy()
        self.sim.step(48)
        # Held across a step, the view shows the new state: it is the same memory.
        self.assertFalse(np.array_equal(before, p))
        np.testing.assert_array_equal(p, self.sim.drones.position)
        self.assertGreater(p[0, 0], before[0, 0])  # flying toward the goal at +x
        # The copy kept the old value.
        np.testing.assert_allclose(before[0], [1, 1, 1], atol=1e-9)

    def test_quaternions_are_unit_and_w_first(self):
        self.sim.step(100)
        q = self.sim.obstacles.quaternion
        np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-9)
        q = self.sim.drones.quaternion
        np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-9)
        self.assertTrue(np.all(np.abs(q[:, 0]) > 0.9))  # nearly level: w dominates

    def test_a_view_outlives_its_simulation(self):
        p = self.sim.drones.position
        expect = p.copy()
        del self.sim
        import gc
        gc.collect()
        np.testing.assert_array_equal(p, expect)

    def test_a_world_without_drones(self):
        sim = cmasim.Simulation(cmasim.load_world(HEAD_ON))
        d = sim.drones
        self.assertEqual((d.position.shape, d.quaternion.shape, d.rotor_speed.shape,
                          d.status.shape), ((0, 3), (0, 4), (0, 0), (0,)))
        self.assertEqual(sim.obstacles.position.shape, (2, 3))

    def test_status_names(self):
        self.assertEqual(cmasim.STATUS_NAMES[self.sim.drones.status[0]], "moving")


class Contacts(unittest.TestCase):
    def test_contacts_started_in_the_last_step(self):
        sim = cmasim.Simulation(cmasim.load_world(HEAD_ON))
        sim.step(300)  # t = 1.25 s: no contact yet
        self.assertEqual(sim.contacts(), [])
        seen = []
        while not sim.done:
            sim.step()
            for c in sim.contacts():
                seen.append((sim.t, c))
        self.assertEqual(len(seen), 1)
        t, (kind, a, b) = seen[0]
        self.assertEqual((kind, a, b), ("obstacle-obstacle", 0, 1))
        self.assertAlmostEqual(t, 1.5, delta=2 / 240)  # a gap of 3 m closing at 2 m/s

    def test_contacts_of_a_multi_tick_step_are_all_kept(self):
        sim = cmasim.Simulation(cmasim.load_world(HEAD_ON))
        sim.step(480)
        self.assertEqual(sim.contacts(), [("obstacle-obstacle", 0, 1)])


class Gil(unittest.TestCase):
    def test_the_gil_is_released_while_stepping(self):
        sim = cmasim.Simulation(cmasim.load_world(SLOW, duration=60))
        count = [0]
        stop = threading.Event()

        def spin():
            while not stop.is_set():
                count[0] += 1

        t = threading.Thread(target=spin)
        t.start()
        time.sleep(0.05)
        before = count[0]
        sim.step(2000)  # a few hundred ms of C++
        during = count[0] - before
        stop.set()
        t.join()
        # With the GIL held the other thread could not have run at all during step().
        self.assertGreater(during, 1000)

    def test_a_second_thread_cannot_step_the_same_simulation_meanwhile(self):
        sim = cmasim.Simulation(cmasim.load_world(SLOW, duration=60))
        errors = []
        started = threading.Event()

        def planner_thread():
            started.wait()
            try:
                sim.step()
            except RuntimeError as e:
                errors.append(str(e))

        t = threading.Thread(target=planner_thread)
        t.start()
        started.set()
        sim.step(5000)
        t.join()
        # Either the other thread came in while stepping (refused) or after (it stepped once).
        self.assertIn(sim.tick, (5000, 5001))
        if sim.tick == 5000:
            self.assertIn("busy", errors[0])


if __name__ == "__main__":
    unittest.main()
