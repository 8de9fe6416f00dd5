"""Ctrl-C stops a long run: KeyboardInterrupt within a fraction of a second."""

import signal
import subprocess
import sys
import textwrap

SCRIPT = textwrap.dedent(
    """
    import signal, sys, time, trustcov
    # A process started in the background inherits SIGINT as ignored (CI
    # runners do this), and Python then installs no KeyboardInterrupt
    # handler. Install it explicitly so the test sees what a terminal user sees.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    print("started", flush=True)
    t0 = time.monotonic()
    try:
        trustcov.run("paper-a", t_end=1e6, progress=False)   # 1e8 steps: hours
    except KeyboardInterrupt:
        print("interrupted after %.1f s" % (time.monotonic() - t0), flush=True)
        # The interpreter is still usable afterwards.
        r = trustcov.run("paper-a", t_end=0.1, progress=False)
        print("after", r.summary["steps"], flush=True)
        sys.exit(0)
    sys.exit(3)
    """
)


def test_ctrl_c_raises_keyboard_interrupt():
    p = subprocess.Popen([sys.executable, "-c", SCRIPT], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "started"
        # Let the run get going (past setup), then press Ctrl-C.
        import time

        time.sleep(1.0)
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=20)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait(timeout=10)
    assert p.returncode == 0, err
    assert "interrupted after" in out
    assert "after 10" in out
