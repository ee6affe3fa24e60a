"""The GIL is released while a graph runs: two Python threads run graphs at
once (with the same values as one after the other), and the interpreter's
main thread keeps running meanwhile. No memory growth over 1,000 runs."""

from __future__ import annotations

import threading
import time

import numpy as np

import fpiac
from conftest import FIG13


def test_two_threads_at_once_give_the_sequential_values():
    g = fpiac.load(FIG13)
    h = fpiac.load(FIG13).set("desired.a", 5.0)
    expected = [g.run(duration=300.0).values, h.run(duration=300.0).values]
    got: list = [None, None]
    spans: list = [None, None]

    def work(i, graph):
        t0 = time.monotonic()
        got[i] = graph.run(duration=300.0).values
        spans[i] = (t0, time.monotonic())

    threads = [threading.Thread(target=work, args=(i, x)) for i, x in enumerate([g, h])]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert np.array_equal(got[0], expected[0]) and np.array_equal(got[1], expected[1])
    # they overlapped in time
    assert spans[0][0] < spans[1][1] and spans[1][0] < spans[0][1]


def test_the_main_thread_runs_python_while_a_graph_runs():
    g = fpiac.load(FIG13)
    done = threading.Event()
    took: list = []

    def work():
        t0 = time.monotonic()
        g.run(duration=2000.0, log="none")
        took.append(time.monotonic() - t0)
        done.set()

    t = threading.Thread(target=work)
    ticks = []
    t.start()
    while not done.is_set():
        ticks.append(time.monotonic())
        sum(range(1000))  # Python bytecode: needs the GIL
    t.join()
    gaps = np.diff(ticks)
    assert took[0] > 0.2, took  # long enough to tell
    # with the GIL held for the whole run, one gap would be the run's length
    assert gaps.max() < 0.1 * took[0] + 0.02, (gaps.max(), took[0])
    assert len(ticks) > 100


def rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


def test_no_memory_growth_over_a_thousand_runs():
    g = fpiac.load(FIG13)
    bad = fpiac.load(FIG13).set("desired.a", -1.0)

    def some(n):
        for _ in range(n):
            r = g.run(duration=0.1)
            assert r.rows == 100
            try:
                bad.run(duration=0.1)
            except fpiac.RunFault as e:
                assert e.result.rows == 72
    some(100)  # warm up: allocator pools, caches
    before = rss_bytes()
    some(1000)
    grown = rss_bytes() - before
    # one run's log is 100 rows x 29 columns x 8 bytes = 23 kB: a leak of
    # the logs alone would be 23 MB (46 MB with the faults')
    assert grown < 3e6, grown
