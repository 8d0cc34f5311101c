"""`import cmasim` under an interpreter that cannot use it says which one it needs (issue 25): an
interpreter without numpy gets an ImportError naming itself, /usr/bin/python3 and python3-numpy,
not a bare "No module named 'numpy'"."""

import os
import shutil
import subprocess
import sys
import unittest

from helpers import SOURCE_DIR  # noqa: F401  (PYTHONPATH to the build tree is set by CTest)

# numpy made unimportable in this interpreter: what a Python without python3-numpy sees.
NO_NUMPY = "import sys; sys.modules['numpy'] = None\nimport cmasim\n"


def import_cmasim(python, code="import cmasim\n"):
    return subprocess.run([python, "-c", code], capture_output=True, text=True, timeout=60,
                          env=dict(os.environ))


class ImportWithoutNumpy(unittest.TestCase):
    def check_message(self, r, python):
        self.assertNotEqual(r.returncode, 0, r.stderr)
        last = r.stderr.strip().splitlines()[-1]
        self.assertTrue(last.startswith("ImportError: cmasim needs numpy"), r.stderr)
        self.assertIn(f"this is {python}", last)
        self.assertIn("/usr/bin/python3", last)
        self.assertIn("python3-numpy", last)

    def test_without_numpy_names_the_interpreter_and_the_package(self):
        self.check_message(import_cmasim(sys.executable, NO_NUMPY), sys.executable)

    def test_with_numpy_it_imports(self):
        r = import_cmasim(sys.executable, "import cmasim; print(cmasim.Simulation.__module__)")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout.strip(), "cmasim")

    def test_another_python_on_path_without_numpy(self):
        # The machine's other interpreters (pyenv's python3 here): whichever lacks numpy.
        others = {shutil.which(n) for n in ("python3", "python3.11", "python")} - {None}
        others = {os.path.realpath(p) for p in others} - {os.path.realpath(sys.executable)}
        tried = 0
        for python in sorted(others):
            if import_cmasim(python, "import numpy").returncode == 0:
                continue
            # A wrapper like pyenv's shim reports its real interpreter as sys.executable.
            exe = subprocess.run([python, "-c", "import sys; print(sys.executable)"],
                                 capture_output=True, text=True, timeout=60).stdout.strip()
            self.check_message(import_cmasim(python), exe)
            tried += 1
        if tried == 0:
            self.skipTest("no other interpreter without numpy on PATH")


if __name__ == "__main__":
    unittest.main()
