# Ctrl-C during a long call (issue 19 item 8): SIGINT reaches Python's handler while FrankSim.step(n) or
# run_scenario() runs in C++ (the GIL released), the call ends early with KeyboardInterrupt, and the sim is
# left consistent (the periods run so far count, it steps again). The signal is sent by a helper thread only
# once the call is seen running, so the tests do not depend on timing; the latency is printed, not asserted
# (a busy machine must not fail them).
import os
import signal
import threading
import time

import pytest

import compliant_control as cc


@pytest.fixture
def default_sigint():
    """Python's own SIGINT handler (raises KeyboardInterrupt), restored afterwards."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def interrupt_when(started, timeout=60.0):
    """A thread that sends SIGINT to this process once started() is true; returns (thread, sent time box)."""
    sent = []

    def run():
        end = time.monotonic() + timeout
        while not started() and time.monotonic() < end:
            time.sleep(0.005)
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    t = threading.Thread(target=run, daemon=True)
    t.start()
    return t, sent


@pytest.mark.parametrize("n", [10**7, 2**40])
def test_ctrl_c_interrupts_a_long_step(default_sigint, n):
    sim = cc.FrankSim("tracking", preset="ideal")
    before = sim.cycles
    thread, sent = interrupt_when(lambda: sim.cycles > before)  # `cycles` is readable while step() runs
    with pytest.raises(KeyboardInterrupt):
        sim.step(n)
    caught = time.monotonic()
    thread.join()
    print(f"step({n}): KeyboardInterrupt {1e3 * (caught - sent[0]):.1f} ms after SIGINT")
    ran = sim.cycles - before
    assert 0 < ran < n, "interrupted before finishing, after it had started"
    o = sim.observe()
    assert o["cycles"] == sim.cycles and o["time"] == pytest.approx((sim.cycles - 1) * sim.period)
    assert sim.step(10) == 10 and sim.cycles == before + ran + 10  # the sim steps on


def test_ctrl_c_interrupts_run_scenario(default_sigint, tmp_path):
    out = tmp_path / "run"
    # pin_insertion: 10 repetitions of 16 s on the realistic plant, far longer than the time to interrupt it.
    thread, sent = interrupt_when(lambda: (out / "log.csv").exists())  # the runner has started
    with pytest.raises(KeyboardInterrupt):
        cc.run_scenario("pin_insertion", out_dir=out)
    caught = time.monotonic()
    thread.join()
    print(f"run_scenario: KeyboardInterrupt {1e3 * (caught - sent[0]):.1f} ms after SIGINT")
    assert not (out / "metrics.json").exists(), "interrupted before finishing (metrics.json is written at the end)"
    # The interpreter and the library are usable afterwards.
    assert cc.FrankSim("tracking", preset="ideal").step(5) == 5
