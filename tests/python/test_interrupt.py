"""Ctrl-C: a real SIGINT during cmasim.run and Simulation.step raises KeyboardInterrupt, and the
run keeps complete rows and an incomplete summary, as `cmasim run` does."""

import json
import os
import signal
import threading
import time
import unittest

import cmasim
from helpers import SLOW, scratch_dir


def sigint_after(seconds):
    timer = threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    return timer


class CtrlC(unittest.TestCase):
    def test_ctrl_c_in_a_long_run(self):
        out = scratch_dir("interrupt")
        world = cmasim.load_world(SLOW, duration=3600)  # an hour: minutes of wall time
        timer = sigint_after(1.0)
        start = time.monotonic()
        try:
            with self.assertRaises(KeyboardInterrupt):
                cmasim.run(world, out=out)
        finally:
            timer.cancel()  # a run that ended by itself must not leave a SIGINT for later
            timer.join()
        elapsed = time.monotonic() - start
        self.assertLess(elapsed, 30)
        with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
            summary = json.load(f)
        self.assertFalse(summary["complete"])
        self.assertEqual(summary["outcome"], "interrupted")
        self.assertGreater(summary["steps"], 0)
        self.assertLess(summary["sim_time"], 3600)
        self.assertFalse(os.path.exists(os.path.join(out, "trajectory.csv.partial")))
        with open(os.path.join(out, "trajectory.csv"), encoding="utf-8") as f:
            lines = f.read().split("\n")
        self.assertEqual(lines[-1], "")  # ends with a complete row
        columns = len(lines[0].split(","))
        self.assertTrue(all(len(row.split(",")) == columns for row in lines[1:-1]))
        self.assertGreater(len(lines), 10)

    def test_ctrl_c_in_a_long_step(self):
        sim = cmasim.Simulation(cmasim.load_world(SLOW, duration=3600))
        timer = sigint_after(0.5)
        try:
            with self.assertRaises(KeyboardInterrupt):
                sim.step(3600 * 240)
        finally:
            timer.cancel()
            timer.join()
        self.assertGreater(sim.tick, 0)
        self.assertLess(sim.tick, 3600 * 240)
        self.assertEqual(sim.step(5), 5)  # still usable


if __name__ == "__main__":
    unittest.main()
