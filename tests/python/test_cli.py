"""The command line and `planner: {type: external}`: validate accepts such a world; run and
render refuse it at its planner block (exit 2), writing nothing."""

import os
import subprocess
import unittest

from helpers import EXTERNAL, scratch_dir, small_world

EXE = os.environ.get("CMASIM_EXE", "")


@unittest.skipUnless(EXE, "CMASIM_EXE names the cmasim executable (set by CTest)")
class CommandLine(unittest.TestCase):
    def setUp(self):
        self.dir = scratch_dir("cli")
        self.world = os.path.join(self.dir, "external.yaml")
        with open(self.world, "w", encoding="utf-8") as f:
            f.write(small_world(EXTERNAL))
        # The planner line of the file, for the location the error must give.
        self.line = 1 + small_world(EXTERNAL).split("\n").index("planner: " + EXTERNAL)

    def test_validate_accepts(self):
        r = subprocess.run([EXE, "validate", self.world], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn(": ok", r.stdout)

    def test_run_and_render_refuse(self):
        out = os.path.join(self.dir, "out")
        for args in (["run", self.world, "--out", out], ["render", self.world, "--out", out]):
            r = subprocess.run([EXE] + args, capture_output=True, text=True)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn(f"{self.world}:{self.line}:10: error: community 'alpha' has an external "
                          "planner", r.stderr)
            self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main()
