"""The GIL is released while C++ computes, runs go side by side in threads, and Ctrl-C
(SIGINT) during a run returns control with the partial result."""

import os
import subprocess
import sys
import textwrap
import threading
import time

from conftest import SOURCE


def test_a_second_thread_keeps_running_while_a_run_computes(pg, quick):
    ticks = []
    done = threading.Event()

    def counter():
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    t = threading.Thread(target=counter)
    t.start()
    t0 = time.monotonic()
    r = pg.run(quick)
    t1 = time.monotonic()
    done.set()
    t.join()
    assert r.ok
    during = [x for x in ticks if t0 < x < t1]
    # With the GIL held for the run, the counter would stop for its whole length; released,
    # it ticks every millisecond or so. A tenth of the possible ticks is far above zero and
    # far below what a loaded machine can still give.
    assert len(during) > 0.1 * (t1 - t0) / 0.001, (len(during), t1 - t0)


def test_two_runs_in_threads_equal_the_same_runs_one_after_the_other(pg, quick):
    a = quick.with_overrides({"bore.clearance": "12 um"})
    b = quick.with_overrides({"bore.clearance": "18 um"})
    out = {}

    def go(name, case):
        out[name] = pg.run(case)

    threads = [threading.Thread(target=go, args=(n, c)) for n, c in (("a", a), ("b", b))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    seq_a, seq_b = pg.run(a), pg.run(b)
    for par, seq in ((out["a"], seq_a), (out["b"], seq_b)):
        assert par.status == seq.status == "converged"
        assert par.summary["statistics"] == seq.summary["statistics"]


SCRIPT = textwrap.dedent("""
    import json, os, signal, sys, threading, time
    import pistongap as pg
    case = pg.load_case(sys.argv[1])  # the baseline: about 9 s on this machine
    # SIGINT to this process after 1 s, from another thread, while the main thread is in
    # the run (as Ctrl-C on a terminal would send it).
    threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    t0 = time.monotonic()
    r = pg.run(case)
    print(json.dumps({"status": r.status, "failure": r.failure, "samples": len(r["moft"]),
                      "seconds": time.monotonic() - t0}))
    # Control is back: the interpreter goes on normally.
    print("after")
""")


def test_sigint_during_a_run_returns_the_partial_result():
    env = dict(os.environ)
    r = subprocess.run([sys.executable, "-c", SCRIPT,
                        os.path.join(SOURCE, "cases", "zhao2021_baseline.toml")],
                       capture_output=True, text=True, env=env, timeout=300, check=False)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.strip().splitlines()
    assert lines[-1] == "after"
    import json  # noqa: PLC0415
    got = json.loads(lines[-2])
    assert got["status"] == "interrupted", got
    assert "KeyboardInterrupt" in got["failure"]
    assert got["samples"] > 0, got  # the partial result
    # The baseline takes about 9 s (docs/performance.md): stopped at the next sample after
    # the signal, the run returns well before it would have ended.
    assert got["seconds"] < 5, got
