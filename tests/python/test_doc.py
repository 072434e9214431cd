# The example of docs/python.md runs and prints what the document shows.
# SPDX-License-Identifier: GPL-2.0-or-later
import os
import re
import subprocess
import sys
import unittest

import eomtest  # noqa: F401  (skips without numpy / with sanitizers)

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


class DocExample(unittest.TestCase):
    def test_example(self):
        with open(os.path.join(ROOT, "docs", "python.md"), encoding="utf-8") as f:
            doc = f.read()
        code = re.search(r"## Example\n\n```python\n(.*?)```", doc, re.S).group(1)
        shown = re.search(r"\nOutput[^\n]*\n\n```\n(.*?)```", doc, re.S).group(1)
        r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, check=True,
                           stdout=subprocess.PIPE)
        self.assertEqual(r.stdout.decode(), shown)


if __name__ == "__main__":
    unittest.main()
