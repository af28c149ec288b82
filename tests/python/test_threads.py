"""The GIL, Ctrl-C and cancellation: the search runs without the GIL, a Cancel token or
SIGINT ends it with the best solution so far, validated."""

import os
import signal
import sys
import subprocess
import threading
import time

import pytest

import sbcorla

LONG = dict(algo="ra", trials=10**9, time_limit=60)  # runs until cancelled


@pytest.fixture(scope="module")
def a20():
    return sbcorla.generate("A", 20, 3)


def test_cancel_from_another_thread_returns_the_best_solution(a20):
    token = sbcorla.Cancel()
    timer = threading.Timer(0.4, token.cancel)
    timer.start()
    r = sbcorla.solve(a20, cancel=token, **LONG)
    timer.join()
    assert token.cancelled
    assert r.stopped_by == "cancelled"
    assert r.status == "feasible" and len(r.assigned) > 0
    assert sbcorla.check(a20, r.solution).valid


def test_a_cancelled_token_stops_at_once(a20):
    token = sbcorla.Cancel()
    token.cancel()
    r = sbcorla.solve(a20, cancel=token, **LONG)
    assert r.stopped_by == "cancelled" and sbcorla.check(a20, r.solution).valid


def test_sigint_raises_keyboard_interrupt_carrying_the_best_solution(a20):
    assert threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.4, os.kill, (os.getpid(), signal.SIGINT))
    try:
        timer.start()
        with pytest.raises(sbcorla.SolveInterrupted) as e:
            sbcorla.solve(a20, **LONG)
    finally:
        timer.join()
        signal.signal(signal.SIGINT, previous)
    assert isinstance(e.value, KeyboardInterrupt)
    r = e.value.result
    assert r.stopped_by == "cancelled" and len(r.assigned) > 0
    assert sbcorla.check(a20, r.solution).valid
    assert "best solution so far" in str(e.value)


def test_ctrl_c_in_a_script(tmp_path):
    """The user's view: a script interrupted by SIGINT gets the result from the exception."""
    script = tmp_path / "interrupted.py"
    script.write_text(
        "import signal, sbcorla, sys\n"
        # A script's usual Ctrl-C, also when this test runs where SIGINT is ignored (a
        # background job), which the child would inherit.
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "p = sbcorla.generate('A', 20, 3)\n"
        "said = []\n"
        "def progress(*_):\n"
        "    if not said:\n"
        "        said.append(print('solving', flush=True))\n"
        "try:\n"
        "    sbcorla.solve(p, algo='ra', trials=10**9, time_limit=60, progress=progress)\n"
        "except sbcorla.SolveInterrupted as e:\n"
        "    print('interrupted', e.result.stopped_by, sbcorla.check(p, e.result.solution).valid, flush=True)\n"
        "    sys.exit(3)\n")
    child = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "solving"
    time.sleep(0.2)  # the search is running: it has reported
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=30)
    assert child.returncode == 3
    assert out.strip() == "interrupted cancelled True"


def test_the_gil_is_released_while_searching(a20):
    counted = 0
    running = threading.Event()
    done = threading.Event()

    def count():
        nonlocal counted
        running.set()
        while not done.is_set():
            counted += 1

    counter = threading.Thread(target=count)
    counter.start()
    running.wait()
    before = counted
    r = sbcorla.solve(a20, algo="ra", trials=10**9, time_limit=0.5)
    during = counted - before
    done.set()
    counter.join()
    assert r.stopped_by == "time_limit"
    # Holding the GIL for the whole search would leave the counter at a few steps at most.
    assert during > 10000


def test_two_solves_in_two_threads_overlap(a20):
    seen = {0: [], 1: []}
    results = {}
    barrier = threading.Barrier(2)

    def run(i):
        barrier.wait()
        results[i] = sbcorla.solve(a20, algo="ra", seed=i + 1, trials=10**9, time_limit=1.2,
                                   progress=lambda *args: seen[i].append(time.monotonic()))

    threads = [threading.Thread(target=run, args=(i,)) for i in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i in (0, 1):
        assert results[i].stopped_by == "time_limit"
        assert sbcorla.check(a20, results[i].solution).valid
        assert len(seen[i]) >= 2
    # Each search reported while the other was still reporting: they ran at the same time.
    assert seen[0][0] < seen[1][-1] and seen[1][0] < seen[0][-1]


def test_solve_from_a_worker_thread_with_cancel(a20):
    token = sbcorla.Cancel()
    out = {}
    worker = threading.Thread(target=lambda: out.update(r=sbcorla.solve(a20, cancel=token, **LONG)))
    worker.start()
    time.sleep(0.3)
    token.cancel()
    worker.join(timeout=30)
    assert not worker.is_alive()
    assert out["r"].stopped_by == "cancelled" and sbcorla.check(a20, out["r"].solution).valid
