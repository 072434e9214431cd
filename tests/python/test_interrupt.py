# Ctrl-C during eom.sweep raises KeyboardInterrupt (not EomError) and leaves
# nothing built behind: no handle alive, the SIGINT handler restored, no
# memory kept; so does a KeyboardInterrupt raised in a callback.
# SPDX-License-Identifier: GPL-2.0-or-later
import gc
import os
import signal
import threading
import time
import unittest

from eomtest import eom, np, data
from test_memory import rss

BICYCLE = data("bicycle.json")


def live_handles():
    gc.collect()
    return [o for o in gc.get_objects() if isinstance(o, eom._Handle) and not o.closed]


class Lib:
    """eom's ctypes library with eom_json_model_build raising
    KeyboardInterrupt on call number `at` (after building: a system is in
    the out pointer, which the sweep must free)."""

    def __init__(self, real, at):
        self._real, self._at, self.calls = real, at, 0

    def __getattr__(self, name):
        return getattr(self._real, name)

    def eom_json_model_build(self, model, out):
        self.calls += 1
        st = self._real.eom_json_model_build(model, out)
        if self.calls == self._at:
            raise KeyboardInterrupt
        return st


class Interrupt(unittest.TestCase):
    def setUp(self):
        self.before = len(live_handles())

    def tearDown(self):
        self.assertEqual(len(live_handles()), self.before, "handles left alive")
        self.assertIs(signal.getsignal(signal.SIGINT), signal.default_int_handler)

    def sweep_with(self, lib, **kw):
        real = eom.lib
        eom.lib = lib
        try:
            return eom.sweep(BICYCLE, "v", np.linspace(0, 10, 40), **kw)
        finally:
            eom.lib = real

    def test_build_callback(self):
        for jobs in (1, 2):
            lib = Lib(eom.lib, 5)
            with self.assertRaises(KeyboardInterrupt):
                self.sweep_with(lib, jobs=jobs, flags=0)
            # 1 build before the sweep, 4 points; then the sweep stops
            # building (at most the points already started by other threads).
            self.assertLessEqual(lib.calls, 5 + jobs, "jobs=%d" % jobs)

    def test_progress_callback(self):
        def progress(done, total):
            if done == 3:
                raise KeyboardInterrupt
        lib = Lib(eom.lib, 0)
        with self.assertRaises(KeyboardInterrupt):
            self.sweep_with(lib, flags=0, progress=progress)
        self.assertLessEqual(lib.calls, 1 + 4)

    def test_sigint(self):
        values = np.linspace(0, 10, 3000)  # some 15 s of work
        for jobs in (1, 2):
            timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
            start = time.monotonic()
            timer.start()
            try:
                with self.assertRaises(KeyboardInterrupt):
                    eom.sweep(BICYCLE, "v", values, jobs=jobs, boundaries=False)
            finally:
                timer.cancel()
            elapsed = time.monotonic() - start
            self.assertLess(elapsed, 5.0, "jobs=%d: the sweep went on after Ctrl-C" % jobs)
            # Afterwards a sweep runs as ever.
            r = eom.sweep(BICYCLE, "v", [4.0, 5.0], jobs=jobs, flags=0)
            self.assertEqual(len(r.points), 2)

    def test_no_leak(self):
        # A bicycle system leaked per interrupted sweep (the one in the out
        # pointer) is some 4 kB: 1000 sweeps would keep 4 MB (measured with
        # the sweep's free of it removed); without a leak they keep < 20 kB.
        def once():
            with self.assertRaises(KeyboardInterrupt):
                self.sweep_with(Lib(eom.lib, 2), flags=0)
        for _ in range(50):
            once()
        gc.collect()
        before = rss()
        for _ in range(1000):
            once()
        gc.collect()
        self.assertLess(rss() - before, 1 << 20)


if __name__ == "__main__":
    unittest.main()
