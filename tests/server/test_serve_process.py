"""`sbcorla serve` as a user runs it: a process started on a free port and stopped by a signal."""

import http.client
import json
import os
import pathlib
import signal
import socket
import subprocess
import time

import pytest

CLI = os.environ.get("SBCORLA_CLI", "build/bin/sbcorla")
SOURCE = pathlib.Path(__file__).resolve().parents[2]


def start(*args):
    proc = subprocess.Popen([CLI, "serve", "--port", "0", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    line = proc.stdout.readline()
    assert "listening on http://127.0.0.1:" in line, line + proc.stderr.read()
    return proc, int(line.rsplit(":", 1)[1])


def call(port, method, path, body=None, headers=None):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
    conn.request(method, path, body=json.dumps(body) if body is not None else None, headers=headers or {})
    res = conn.getresponse()
    data = res.read()
    conn.close()
    return res.status, json.loads(data) if data else None


def test_sigterm_ends_running_jobs_with_their_best_written_and_exits_0(tmp_path):
    proc, port = start("--results", str(tmp_path))
    status, problem = call(port, "POST", "/api/problems/generate", {"application": "A", "robots": 25, "seed": 1})
    assert status == 201
    status, job = call(port, "POST", "/api/jobs", {"problem": problem["id"], "algorithm": "hybrid", "time_limit": 300})
    assert status == 202
    for _ in range(500):  # until its first plan
        _, state = call(port, "GET", f"/api/jobs/{job['id']}")
        if state["assigned"] > 0:
            break
        time.sleep(0.02)
    assert state["assigned"] > 0
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=60) == 0
    err = proc.stderr.read()
    assert "stopping" in err and "stopped" in err
    solution = tmp_path / f"{job['id']}.json"
    assert solution.exists()
    team = tmp_path / "team"
    subprocess.run([CLI, "generate", "--app", "A", "--robots", "25", "--seed", "1", "--out", str(team)], check=True,
                   capture_output=True)
    check = subprocess.run([CLI, "check", "--team", str(team / "team.yaml"), "--task", str(team / "task.yaml"),
                            "--solution", str(solution)], capture_output=True, text=True)
    assert check.returncode == 0, check.stdout + check.stderr
    assert json.loads(solution.read_text())["stats"]["stopped_by"] == "cancelled"


def test_a_restarted_server_numbers_its_jobs_after_the_results_there(tmp_path):
    (tmp_path / "j7.json").write_text("{}")
    proc, port = start("--results", str(tmp_path))
    try:
        _, problem = call(port, "POST", "/api/problems/generate", {"application": "A", "robots": 3})
        _, job = call(port, "POST", "/api/jobs", {"problem": problem["id"], "algorithm": "ca", "time_limit": 5})
        assert job["id"] == "j8"
    finally:
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=60) == 0
    assert (tmp_path / "j7.json").read_text() == "{}"


def test_another_address_than_loopback_needs_a_token(tmp_path):
    run = subprocess.run([CLI, "serve", "--host", "0.0.0.0", "--port", "0"], capture_output=True, text=True, timeout=30)
    assert run.returncode == 2
    assert "--token-file" in run.stderr
    short = tmp_path / "short"
    short.write_text("abc\n")
    run = subprocess.run([CLI, "serve", "--port", "0", "--token-file", str(short)], capture_output=True, text=True,
                         timeout=30)
    assert run.returncode == 2 and "at least 16" in run.stderr


def test_with_a_token_file_requests_need_the_token(tmp_path):
    token = tmp_path / "token"
    token.write_text("0123456789abcdef-token\n")
    token.chmod(0o600)
    proc, port = start("--token-file", str(token))
    try:
        assert call(port, "GET", "/api/health")[0] == 401
        assert call(port, "GET", "/api/health", headers={"Authorization": "Bearer 0123456789abcdef-token"})[0] == 200
    finally:
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=60) == 0


def test_a_port_in_use_is_reported():
    holder = socket.socket()
    holder.bind(("127.0.0.1", 0))
    holder.listen()
    port = holder.getsockname()[1]
    try:
        run = subprocess.run([CLI, "serve", "--port", str(port)], capture_output=True, text=True, timeout=30)
    finally:
        holder.close()
    assert run.returncode == 4
    assert "cannot listen" in run.stderr


def test_a_client_that_sends_nothing_is_dropped_and_costs_nothing():
    proc, port = start("--read-timeout", "1")
    try:
        idle = [socket.create_connection(("127.0.0.1", port)) for _ in range(20)]
        slow = socket.create_connection(("127.0.0.1", port))
        slow.sendall(b"GET /api/health HTTP/1.1\r\nHost: x\r\n")  # never finishes its headers
        assert call(port, "GET", "/api/health")[0] == 200  # others are served meanwhile
        time.sleep(2.5)
        for s in idle + [slow]:
            s.settimeout(5)  # a socket the server kept open would raise socket.timeout here
            data = b""
            while chunk := s.recv(4096):
                data += chunk
            s.close()
            # closed, or answered 400/408 for the request it never finished, then closed
            assert data == b"" or data.startswith((b"HTTP/1.1 400", b"HTTP/1.1 408")), data[:100]
        assert call(port, "GET", "/api/health")[0] == 200
    finally:
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=60) == 0


def test_help_explains_the_safety_options():
    run = subprocess.run([CLI, "serve", "--help"], capture_output=True, text=True, timeout=30)
    assert run.returncode == 0
    for option in ("--host", "--token-file", "--max-body-mb", "--jobs", "--results", "--repo"):
        assert option in run.stdout


@pytest.mark.parametrize("flag,target,message", [
    ("--token-file", "/dev/zero", "must be a regular file, got a character device"),  # was read without end
    ("--token-file", "fifo", "must be a regular file, got a FIFO"),  # hung
    ("--repo", ".", "must be a repository file, got a directory"),  # started, failing each request
    ("--repo", "missing/r.db", "directory missing does not exist"),
    ("--repo", "notes.txt", "file is not a database"),
])
def test_files_that_cannot_serve_are_refused_at_start(tmp_path, flag, target, message):
    os.mkfifo(tmp_path / "fifo")
    (tmp_path / "notes.txt").write_text("not a repository\n")
    run = subprocess.run([os.path.abspath(CLI), "serve", "--port", "0", flag, target], capture_output=True, text=True,
                         timeout=30, cwd=tmp_path)
    assert run.returncode == 2, run.stderr
    assert message in run.stderr
    assert "listening" not in run.stdout


def test_sigterm_stops_a_server_whose_output_pipe_is_closed():
    # `sbcorla serve | head -2`: the message on stopping failed to write and the server hung.
    proc = subprocess.Popen([CLI, "serve", "--port", "0", "--web-root", "/nonexistent"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    assert proc.stdout.readline().startswith(b"sbcorla serve: listening on")
    assert b"no web page" in proc.stderr.readline()
    proc.stdout.close()
    proc.stderr.close()
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=10) == 0
