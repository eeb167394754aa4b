"""Ctrl-C in a real process: SIGINT while the compiled march runs ends with ``flamespec: interrupted``, exit 130,
promptly, and no output file (new or partial) left behind; an older output survives untouched."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_sigint_during_the_march(tmp_path):
    old = tmp_path / "old.exr"
    old.write_bytes(b"an earlier render")
    cmd = [sys.executable, "-m", "flamespec.cli.main", "render", "--example", "pool-fire", "--resolution", "128",
           "--width", "512", "--height", "512", "--bins", "80", "--spp", "4", "-o", str(old), "--png",
           str(tmp_path / "new.png"), "--no-progress"]   # 4 passes: a march of several seconds even on a fast machine
    # the child starts with SIGINT at its default (a runner started in the background, `cmd &`, has it ignored,
    # and Python then installs no KeyboardInterrupt handler): the test sees flamespec's handling, not the shell's
    proc = subprocess.Popen(cmd, cwd=tmp_path, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"},
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    lines = []
    deadline = time.monotonic() + 300
    for line in proc.stderr:                             # wait until the march starts (after preprocessing)
        lines.append(line)
        if line.startswith("preprocessing"):
            break
        assert time.monotonic() < deadline, "".join(lines)
    time.sleep(0.5)
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    _, rest = proc.communicate(timeout=120)
    waited = time.monotonic() - sent
    err = "".join(lines) + rest
    if proc.returncode == 0:
        pytest.skip(f"the march ended before the signal arrived ({err[-200:]})")
    assert proc.returncode == 130, err
    assert err.strip().splitlines()[-1] == "flamespec: interrupted", err
    assert "Traceback" not in err
    assert waited < 30, f"took {waited:.1f} s to stop"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.exr"]
    assert old.read_bytes() == b"an earlier render"
