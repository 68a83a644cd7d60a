"""--scheduler against peers that are not Dask schedulers (issue 30): a port that accepts
and never answers, one that answers garbage (an HTTP server), one that closes at once, and
bad addresses. Each is one line on stderr and exit code 2, within the --scheduler-timeout
(default 10 s), and SIGINT and SIGTERM stop a connect at once. The peers are sockets of this
test on 127.0.0.1, closed at the end; every command is a subprocess with a time limit."""

import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from placement_cases import floor_seam

BIN = Path(sys.executable).parent
LIMIT_S = 180  # a hang fails the test here, not the suite


class Peer:
    """A listening socket on 127.0.0.1 that treats each connection by ``mode``: "silent"
    (accepts, never answers), "http" (reads, then answers as an HTTP server does to a
    request it cannot parse), "garbage" (sends random bytes at once), "close" (closes)."""

    def __init__(self, mode: str):
        self.mode = mode
        self.sock = socket.create_server(("127.0.0.1", 0))
        self.port = self.sock.getsockname()[1]
        self.accepted = 0
        self.conns = []
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.thread.start()

    @property
    def address(self) -> str:
        return f"tcp://127.0.0.1:{self.port}"

    def _serve(self):
        while True:
            try:
                conn, _ = self.sock.accept()
            except OSError:  # closed
                return
            self.conns.append(conn)
            self.accepted += 1
            try:
                if self.mode == "http":
                    conn.settimeout(30)
                    conn.recv(65536)
                    conn.sendall(b"HTTP/1.1 400 Bad Request\r\nContent-Length: 11\r\n\r\nBad Request")
                elif self.mode == "garbage":
                    conn.sendall(os.urandom(4096))
                elif self.mode == "close":
                    conn.close()
            except OSError:
                pass

    def close(self):
        self.sock.close()
        for c in self.conns:
            c.close()
        self.thread.join(5)


@pytest.fixture
def peer(request):
    p = Peer(request.param)
    try:
        yield p
    finally:
        p.close()


@pytest.fixture(scope="module")
def case_file(tmp_path_factory):
    return floor_seam(tmp_path_factory.mktemp("scheduler"))


def _place(case_file, out, *extra):
    return [BIN / "weldcpp", "place", case_file, "--robot", "ur_like", "--base", "A", "--span-m", "0", "--quiet",
            "--out", str(out), *extra]


def _run(argv):
    return subprocess.run(argv, capture_output=True, text=True, timeout=LIMIT_S, check=False)


def _one_line(run, code: int, *parts: str):
    lines = run.stderr.strip().splitlines()
    assert run.returncode == code and len(lines) == 1, run.stderr
    assert all(p in lines[0] for p in parts), run.stderr
    return lines[0]


@pytest.mark.parametrize("peer", ["silent"], indirect=True)
def test_a_silent_peer_is_one_line_after_the_default_timeout(case_file, peer, tmp_path):
    # issue 30: was a hang of 855 s (the handshake has no timeout in dask.distributed).
    run = _run(_place(case_file, tmp_path / "out", "--scheduler", peer.address))
    _one_line(run, 2, f"weldcpp place: --scheduler {peer.address}: connected, but no Dask scheduler answered "
                      "within 10 s")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("peer", ["silent"], indirect=True)
def test_scheduler_timeout_sets_the_wait(case_file, peer, tmp_path):
    run = _run(_place(case_file, tmp_path / "out", "--scheduler", peer.address, "--scheduler-timeout", "0.5"))
    _one_line(run, 2, "no Dask scheduler answered within 0.5 s", "--scheduler-timeout")


@pytest.mark.parametrize("peer", ["http", "garbage"], indirect=True)
def test_a_peer_that_is_not_dask_is_one_line(case_file, peer, tmp_path):
    # issue 30: an HTTP server's answer was a 49-line traceback about a 6 EiB array.
    run = _run(_place(case_file, tmp_path / "out", "--scheduler", peer.address))
    _one_line(run, 2, f"--scheduler {peer.address}: does not speak Dask's protocol")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("peer", ["close"], indirect=True)
def test_a_peer_that_closes_is_one_line(case_file, peer, tmp_path):
    run = _run(_place(case_file, tmp_path / "out", "--scheduler", peer.address))
    _one_line(run, 2, f"--scheduler {peer.address}: closed the connection without answering as a Dask scheduler")


def test_a_closed_port_is_one_line_at_once(case_file, tmp_path):
    with socket.create_server(("127.0.0.1", 0)) as s:
        port = s.getsockname()[1]  # free once closed: nobody listens there
    run = _run(_place(case_file, tmp_path / "out", "--scheduler", f"tcp://127.0.0.1:{port}"))
    _one_line(run, 2, f"--scheduler tcp://127.0.0.1:{port}: cannot connect (Connection refused)")


@pytest.mark.parametrize("peer", ["silent"], indirect=True)
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_stops_the_connect(case_file, peer, sig, tmp_path):
    # issue 30: SIGINT and SIGTERM were deferred while the client connected, so ignored.
    # The default timeout (10 s): the signal comes 0.5 s into the connect, and must end it.
    proc = subprocess.Popen(_place(case_file, tmp_path / "out", "--scheduler", peer.address),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + LIMIT_S
        while not peer.accepted and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        assert peer.accepted, proc.communicate(timeout=LIMIT_S)
        time.sleep(0.5)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    lines = err.strip().splitlines()
    stopped = f"weldcpp place: stopped by {sig.name}; nothing was left half-written"
    assert proc.returncode == 128 + sig and lines == [stopped], err
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("address, part", [
    ("", "expected tcp://HOST:PORT, got an empty string"),  # issue 30: ran locally without a word
    ("  ", "expected tcp://HOST:PORT, got an empty string"),
    ("foo", "foo: expected tcp://HOST:PORT"),
    ("tcp://127.0.0.1:99999", "port 99999 is not in 1..65535"),
    ("tcp://127.0.0.1:x", "port 'x' is not a number"),
    ("http://127.0.0.1:8786", "unknown scheme 'http'"),
    ("inproc://x", "unknown scheme 'inproc'"),
    ("tcp://:8786", "no host"),
])
def test_a_bad_address_is_one_line(case_file, address, part, tmp_path):
    run = _run(_place(case_file, tmp_path / "out", "--scheduler", address))
    _one_line(run, 2, "weldcpp place: argument --scheduler: ", part)


@pytest.mark.parametrize("command", [
    ["study", "case1", "--placement", "--no-plots", "--no-relaxed"],
    ["sensitivity", "case1"],
])
def test_an_empty_scheduler_is_an_error_for_every_command(command, tmp_path):
    run = _run([BIN / "weldcpp", *command, "--out", str(tmp_path / "out"), "--scheduler", ""])
    _one_line(run, 2, f"weldcpp {command[0]}: argument --scheduler: expected tcp://HOST:PORT, got an empty string")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf", "soon"])
def test_a_bad_timeout_is_one_line(case_file, value, tmp_path):
    run = _run(_place(case_file, tmp_path / "out", "--scheduler", "tcp://127.0.0.1:8786", "--scheduler-timeout",
                      value))
    _one_line(run, 2, "argument --scheduler-timeout: expected seconds")


def test_a_timeout_without_a_scheduler_is_an_error(case_file, tmp_path):
    run = _run(_place(case_file, tmp_path / "out", "--jobs", "0", "--scheduler-timeout", "5"))
    _one_line(run, 2, "weldcpp place: --scheduler-timeout: only with --scheduler")


def test_a_scheduler_without_a_task_for_it_is_an_error(tmp_path):
    # Was: `study --scheduler X` without --placement or --sensitivity ran locally without a word.
    run = _run([BIN / "weldcpp", "study", "case1", "--no-plots", "--out", str(tmp_path / "out"), "--scheduler",
                "tcp://127.0.0.1:9"])
    _one_line(run, 2, "weldcpp study: --scheduler: only the --placement and --sensitivity tasks run on a scheduler")
    assert not (tmp_path / "out").exists()
