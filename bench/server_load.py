#!/usr/bin/env python3
"""A bounded load test of `sbcorla serve` on 127.0.0.1 (docs/server.md).

Starts the server itself (a free port, a token, results in a temporary folder), then, for
each round: solve jobs on generated 25-robot teams posted by concurrent clients with short
limits, mixed with malformed, oversized and unauthorised requests and clients that drop their
event streams. Checks that every job ends with a solution the validator accepts, that every
bad request gets its 4xx, that the server's resident memory after the last round is within a
tolerance of the first's, and that SIGTERM ends it with exit 0. Prints the figures and writes
them as CSV (--csv). Exit 0 when every check holds, 1 otherwise.

Only the standard library: Debian's python3 runs it as it is.
"""

import argparse
import http.client
import json
import os
import random
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time

TOKEN = "load-test-token-0123456789"


class Server:
    def __init__(self, cli, jobs, results, extra):
        self.token_file = os.path.join(results, "token")
        with open(self.token_file, "w") as f:
            f.write(TOKEN + "\n")
        os.chmod(self.token_file, 0o600)
        self.proc = subprocess.Popen(
            [cli, "serve", "--port", "0", "--token-file", self.token_file, "--jobs", str(jobs),
             "--queue", "100000", "--results", results, "--max-body-mb", "1", "--read-timeout", "2"] + extra,
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline()
        if "listening on" not in line:
            raise SystemExit("the server did not start: " + line + self.proc.stderr.read())
        self.port = int(line.rsplit(":", 1)[1])

    def rss_kb(self, field="VmRSS"):
        """VmRSS: all resident memory; RssAnon: the part not backed by files (heap, stacks), where
        a leak would show; RssFile: the program's own pages read in."""
        with open(f"/proc/{self.proc.pid}/status") as f:
            for line in f:
                if line.startswith(field + ":"):
                    return int(line.split()[1])
        return 0

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        try:
            return self.proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            return -9


def request(port, method, path, body=None, token=TOKEN, timeout=120, content_type="application/json"):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    headers = {"Content-Type": content_type}
    if token:
        headers["Authorization"] = "Bearer " + token
    if isinstance(body, (dict, list)):
        body = json.dumps(body)
    conn.request(method, path, body=body, headers=headers)
    res = conn.getresponse()
    data = res.read()
    conn.close()
    return res.status, data


def wait_for_end(port, job):
    """Follows the job's event stream to its end; returns the seconds from submission."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=300)
    conn.request("GET", f"/api/jobs/{job}/events", headers={"Authorization": "Bearer " + TOKEN})
    res = conn.getresponse()
    end = None
    while True:
        line = res.fp.readline()
        if not line:
            break
        if line.startswith(b"event: end"):
            end = json.loads(res.fp.readline()[len(b"data: "):])
            break
    conn.close()
    return end


def bad_requests(port, problem, count, rng):
    """Sends `count` bad requests; returns the ones that did not get the expected 4xx."""
    big = "x" * (1024 * 1024 + 10)
    kinds = [
        ("POST", "/api/jobs", "{\"problem\": ", TOKEN, 400),                      # not JSON
        ("POST", "/api/jobs", {"problem": problem, "time_limit": "x"}, TOKEN, 400),  # wrong kind
        ("POST", "/api/jobs", {"problem": problem, "colour": 1}, TOKEN, 400),     # unknown field
        ("POST", "/api/jobs", {"problem": "p999999"}, TOKEN, 404),                # no such problem
        ("POST", "/api/problems", "team:\n  sensors: {g: {cost: -1}}\n", TOKEN, 400),  # bad YAML
        ("POST", "/api/problems", big, TOKEN, 413),                              # oversized
        ("GET", "/api/health", None, None, 401),                                 # no token
        ("GET", "/api/health", None, "wrong-token-0123456789", 401),             # wrong token
        ("GET", "/api/jobs/j0", None, TOKEN, 404),                               # no such job
        ("POST", "/api/jobs", "[" * 5000 + "]" * 5000, TOKEN, 400),               # too deep
    ]
    failures = []
    for i in range(count):
        method, path, body, token, expected = kinds[i % len(kinds)] if i < len(kinds) else rng.choice(kinds)
        try:
            status, data = request(port, method, path, body, token=token)
            if status != expected or "error" not in json.loads(data):
                failures.append((path, expected, status, data[:200]))
        except (OSError, http.client.HTTPException) as e:
            # An oversized body may be refused before it is all sent: the 413 arrives, or the
            # connection is reset once the server has answered. Anything else is a failure.
            if expected != 413:
                failures.append((path, expected, repr(e), b""))
    return failures


def drop_streams(port, job, count):
    """Opens `count` event streams and hangs up on each after its first bytes."""
    for _ in range(count):
        s = socket.create_connection(("127.0.0.1", port), timeout=10)
        s.sendall(f"GET /api/jobs/{job}/events HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer {TOKEN}\r\n\r\n".encode())
        s.recv(64)
        s.close()


def run_round(server, args, problem):
    """One round; every round is the same (the same problem, the same algorithms per client)."""
    rng = random.Random(args.seed)
    port = server.port
    latencies, ends, lock = [], [], threading.Lock()
    drawn = [rng.choice(args.algorithms) for _ in range(args.jobs)]
    plans = [drawn[i::args.clients] for i in range(args.clients)]

    def client(algorithms):
        for algo in algorithms:
            t0 = time.monotonic()
            status, data = request(port, "POST", "/api/jobs",
                                   {"problem": problem, "algorithm": algo, "time_limit": args.limit})
            if status != 202:
                with lock:
                    ends.append(("refused", status, data[:200]))
                continue
            job = json.loads(data)["id"]
            end = wait_for_end(port, job)
            elapsed = time.monotonic() - t0
            # Fetched and checked at once: the server keeps only its last --keep-jobs ended jobs.
            status, solution = request(port, "GET", f"/api/jobs/{job}/solution")
            verdict = b"{}"
            if status == 200:
                status, verdict = request(port, "POST", "/api/check",
                                          {"problem": problem, "solution": json.loads(solution)})
            good = end is not None and end.get("valid") and status == 200 and json.loads(verdict).get("valid")
            with lock:
                latencies.append(elapsed)
                ends.append((job, end if good else None, verdict[:200]))

    started = time.monotonic()
    threads = [threading.Thread(target=client, args=(plan,)) for plan in plans]
    for t in threads:
        t.start()
    t_bad = time.monotonic()
    failures = bad_requests(port, problem, args.bad, rng)
    bad_wall = time.monotonic() - t_bad
    # Streams dropped while jobs run.
    _, listing = request(port, "GET", "/api/jobs")
    running = [j["id"] for j in json.loads(listing) if j["state"] in ("running", "queued")]
    if running:
        drop_streams(port, running[0], args.drop)
    for t in threads:
        t.join()
    wall = time.monotonic() - started

    invalid = [(job, verdict) for job, end, verdict in ends if job == "refused" or end is None]
    time.sleep(1.5)  # the dropped streams notice at their next write
    _, health = request(port, "GET", "/api/health")
    return {
        "jobs": len(ends), "invalid": invalid, "bad_failures": failures, "wall_s": wall,
        "requests_per_s": (len(ends) * 4 + args.bad + args.drop) / wall,
        "bad_per_s": args.bad / bad_wall if bad_wall > 0 else float("nan"),
        "p50_s": statistics.median(latencies) if latencies else float("nan"),
        "p99_s": sorted(latencies)[max(0, int(len(latencies) * 0.99) - 1)] if latencies else float("nan"),
        "rss_mb": server.rss_kb() / 1024, "anon_mb": server.rss_kb("RssAnon") / 1024,
        "file_mb": server.rss_kb("RssFile") / 1024, "open_streams": json.loads(health)["streams"],
        "heap_mb": json.loads(health)["memory"]["heap_in_use_mb"],
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", default=os.environ.get("SBCORLA_CLI", "build/bin/sbcorla"))
    ap.add_argument("--jobs", type=int, default=200, help="solve jobs per round (default 200)")
    ap.add_argument("--clients", type=int, default=8, help="concurrent clients posting them (default 8)")
    ap.add_argument("--limit", type=float, default=1.0, help="each job's time limit in seconds (default 1)")
    ap.add_argument("--robots", type=int, default=25, help="team size, application A (default 25)")
    ap.add_argument("--bad", type=int, default=1000, help="bad requests per round (default 1000)")
    ap.add_argument("--drop", type=int, default=50, help="event streams dropped per round (default 50)")
    ap.add_argument("--rounds", type=int, default=2, help="identical rounds (default 2)")
    ap.add_argument("--server-jobs", type=int, default=2, help="the server's --jobs (default 2, the cores)")
    ap.add_argument("--algorithms", default="hybrid,ca,ra,el,exact", help="what the jobs run, chosen at random")
    ap.add_argument("--memory-tolerance", type=float, default=0.10,
                    help="the last round's resident memory may exceed the first's by this share (default 0.10)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--csv", help="append one row per round to this CSV file")
    args = ap.parse_args()
    args.algorithms = args.algorithms.split(",")
    ok = True
    with tempfile.TemporaryDirectory(prefix="sbcorla-load-") as results:
        server = Server(args.cli, args.server_jobs, results, [])
        rounds = []
        try:
            status, data = request(server.port, "POST", "/api/problems/generate",
                                   {"application": "A", "robots": args.robots, "seed": args.seed})
            assert status == 201, data
            problem = json.loads(data)["id"]
            for r in range(args.rounds):
                fig = run_round(server, args, problem)
                rounds.append(fig)
                print(f"round {r + 1}: {fig['jobs']} jobs in {fig['wall_s']:.1f} s, {fig['requests_per_s']:.1f} "
                      f"requests/s in all ({fig['bad_per_s']:.0f}/s of the bad ones, from one client while the jobs ran), job end p50 {fig['p50_s']:.3f} s p99 {fig['p99_s']:.3f} s, "
                      f"resident {fig['rss_mb']:.1f} MB (anonymous {fig['anon_mb']:.1f}, file-backed {fig['file_mb']:.1f}; "
                      f"heap in use {fig['heap_mb']:.1f} MB), {len(fig['invalid'])} without a valid solution, "
                      f"{len(fig['bad_failures'])} bad requests not refused as they should be, "
                      f"{fig['open_streams']} streams left open", flush=True)
                for item in fig["invalid"][:5] + fig["bad_failures"][:5]:
                    print("  ", item)
                ok &= fig["jobs"] == args.jobs and not fig["invalid"] and not fig["bad_failures"]
                ok &= fig["open_streams"] == 0
        finally:
            code = server.stop()
        files = [f for f in os.listdir(results) if f.endswith(".json")]
        print(f"SIGTERM: exit {code}; {len(files)} solution files written")
        ok &= code == 0 and len(files) == args.jobs * args.rounds
        if len(rounds) >= 2:
            growth = rounds[-1]["rss_mb"] / rounds[0]["rss_mb"] - 1
            print(f"resident memory: {rounds[0]['rss_mb']:.1f} MB after round 1, {rounds[-1]['rss_mb']:.1f} MB after "
                  f"round {len(rounds)} ({growth * 100:+.1f} %, tolerance {args.memory_tolerance * 100:.0f} %)")
            ok &= growth <= args.memory_tolerance
        if args.csv:
            new = not os.path.exists(args.csv)
            with open(args.csv, "a") as f:
                if new:
                    f.write("round,jobs,clients,limit_s,robots,bad,dropped,wall_s,requests_per_s,bad_per_s,p50_s,p99_s,rss_mb\n")
                for i, fig in enumerate(rounds):
                    f.write(f"{i + 1},{fig['jobs']},{args.clients},{args.limit},{args.robots},{args.bad},{args.drop},"
                            f"{fig['wall_s']:.2f},{fig['requests_per_s']:.1f},{fig['bad_per_s']:.1f},{fig['p50_s']:.3f},{fig['p99_s']:.3f},"
                            f"{fig['rss_mb']:.1f}\n")
    print("load test:", "passed" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
