"""`weldcpp view` on bad input (issue 13): an unknown case, robot, base, seam, camera or
posture, a bad --export file or --study folder give one line on stderr and exit 2 and
write nothing; a busy port is said, and the viewer serves on the next free one."""

from __future__ import annotations

import socket
import subprocess
import sys
import time

import pytest

BAD = [
    (["view", "case9", "--seam", "1.2"], "unknown case 'case9'"),
    (["view", "case4", "--robot", "kuka", "--seam", "1.2"], "unknown robot 'kuka'"),
    (["view", "case4", "--base", "Z", "--seam", "1.2"], "unknown base 'Z'"),
    (["view", "case4", "--seam", "9.9"], "unknown seam '9.9'"),
    (["view", "case4", "--seam", "1.2", "--camera", "left"], "unknown camera 'left'"),
    (["view", "case4", "--seam", "1.2", "--posture", "S+E+W9"], "unknown posture 'S+E+W9'"),
    (["view", "case4", "--seam", "1.2", "--port", "70000"], "--port 70000"),
]


def weldcpp(*args, **kw):
    return subprocess.run([sys.executable, "-m", "weldcpp.cli", *args], capture_output=True, text=True, timeout=120,
                          check=False, **kw)


@pytest.mark.parametrize("argv, words", BAD)
def test_unknown_names_give_one_line_and_exit_2(argv, words, tmp_path):
    out = tmp_path / "page.html"
    p = weldcpp(*argv, "--export", str(out))
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("weldcpp view: ") and words in lines[0], p.stderr
    assert not out.exists()


def test_bad_export_file_and_study_folder(tmp_path):
    p = weldcpp("view", "case4", "--seam", "1.2", "--export", str(tmp_path / "page.txt"))
    assert p.returncode == 2 and "expected an .html file" in p.stderr and len(p.stderr.splitlines()) == 1
    p = weldcpp("view", "case4", "--seam", "1.2", "--study", str(tmp_path / "nowhere"),
                "--export", str(tmp_path / "page.html"))
    assert p.returncode == 2 and "cannot read" in p.stderr and "study.json" in p.stderr, p.stderr
    (tmp_path / "study.json").write_text("{not json")
    p = weldcpp("view", "case4", "--seam", "1.2", "--study", str(tmp_path), "--export", str(tmp_path / "page.html"))
    assert p.returncode == 2 and "not valid JSON" in p.stderr, p.stderr
    assert not list(tmp_path.glob("*.html")) and not list(tmp_path.glob(".*tmp*"))


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_busy_port_is_said_and_the_next_free_one_served():
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        proc = subprocess.Popen([sys.executable, "-m", "weldcpp.cli", "view", "case4", "--seam", "1.2", "--port",
                                 str(port)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            lines, end = [], time.monotonic() + 120
            while time.monotonic() < end and not any("Ctrl+C stops" in x for x in lines):
                line = proc.stdout.readline()
                if not line:
                    break
                lines.append(line)
            said = "".join(lines)
            assert f"port {port} is busy; serving on port" in said, (said, proc.stderr.read() if proc.poll() else "")
            served = int(said.split("serving on port ")[1].split()[0])
            assert served != port
            with socket.create_connection(("127.0.0.1", served), timeout=10):
                pass  # the viewer answers there
        finally:
            proc.terminate()
            proc.wait(timeout=30)
