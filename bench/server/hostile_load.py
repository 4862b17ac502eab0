#!/usr/bin/env python3
"""Hostile load on a `rulelab serve` it starts itself (docs/reliability.md):

  slow     N connections that send an unfinished head (one header line every 2 s) and M open
           event streams, then 100 health probes: p50/p99 latency and the server's RSS.
  cycles   K create/step/delete cycles of a rules-world session: RSS before, after, growth.
  compression  GET .../history of an N-step session with Accept-Encoding br, gzip, identity.

  python3 bench/server/hostile_load.py --rulelab build/cli/rulelab slow --slow 500 --streams 200
  python3 bench/server/hostile_load.py --rulelab build/cli/rulelab cycles --cycles 10000
"""
import argparse
import http.client
import json
import os
import re
import socket
import subprocess
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def start(rulelab, extra):
    tmp = tempfile.mkdtemp(prefix="rulelab-bench-")
    args = [rulelab, "serve", "--port", "0", "--db", os.path.join(tmp, "db"), "--web", os.path.join(ROOT, "web"),
            "--data", os.path.join(ROOT, "data"), "--openapi", os.path.join(ROOT, "api", "openapi.yaml")] + extra
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    port = int(re.search(r":(\d+)/", proc.stdout.readline()).group(1))
    return proc, port


def call(port, method, path, body=None):
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
    c.request(method, path, body=json.dumps(body) if body is not None else (b"" if method == "POST" else None),
              headers={"Content-Type": "application/json"})
    r = c.getresponse()
    data = r.read()
    c.close()
    return r.status, data


def slow(args):
    proc, port = start(args.rulelab, ["--max-streams", str(args.streams + 8)])
    socks, stop = [], threading.Event()
    try:
        _, body = call(port, "POST", "/api/v1/sessions", {"world": {"kind": "rules", "name": "slippery"}})
        sid = json.loads(body)["id"]
        for _ in range(args.slow):
            s = socket.create_connection(("127.0.0.1", port))
            s.sendall(b"GET /api/v1/health HTTP/1.1\r\nHost: x\r\n")
            socks.append(s)
        for _ in range(args.streams):
            s = socket.create_connection(("127.0.0.1", port))
            s.sendall(f"GET /api/v1/sessions/{sid}/events HTTP/1.1\r\nHost: x\r\n\r\n".encode())
            socks.append(s)

        def drip():  # one more header line every 2 s on each slow connection
            while not stop.wait(2):
                for s in socks[:args.slow]:
                    try:
                        s.sendall(b"X-Drip: 1\r\n")
                    except OSError:
                        pass
        threading.Thread(target=drip, daemon=True).start()
        time.sleep(1)
        ms, failed = [], 0
        for _ in range(100):
            t0 = time.time()
            try:
                status, _ = call(port, "GET", "/api/v1/health")
                failed += status != 200
            except OSError:
                failed += 1
            ms.append(1000 * (time.time() - t0))
            time.sleep(0.02)
        ms.sort()
        _, metrics = call(port, "GET", "/metrics")
        subs = re.search(rb"rulelab_event_subscribers (\d+)", metrics).group(1).decode()
        print(f"slow={args.slow} streams={args.streams} (open per /metrics: {subs}) health probes=100 failed={failed} "
              f"p50={ms[49]:.2f} ms p99={ms[98]:.2f} ms max={ms[99]:.2f} ms rss={rss_mb(proc.pid):.1f} MB")
    finally:
        stop.set()
        for s in socks:
            s.close()
        proc.terminate()
        proc.wait()


def cycles(args):
    proc, port = start(args.rulelab, [])
    try:
        def cycle():
            _, body = call(port, "POST", "/api/v1/sessions", {"world": {"kind": "rules", "name": "slippery"}})
            sid = json.loads(body)["id"]
            call(port, "POST", f"/api/v1/sessions/{sid}/steps", {})
            call(port, "DELETE", f"/api/v1/sessions/{sid}")
        for _ in range(args.warmup):
            cycle()
        def heap_mb():
            _, metrics = call(port, "GET", "/metrics")
            return int(re.search(rb"rulelab_heap_in_use_bytes (\d+)", metrics).group(1)) / 1e6
        before, heap_before = rss_mb(proc.pid), heap_mb()
        t0 = time.time()
        for i in range(args.cycles):
            cycle()
            if args.every and (i + 1) % args.every == 0:
                print(f"  after {i + 1}: rss={rss_mb(proc.pid):.1f} MB heap in use={heap_mb():.1f} MB", flush=True)
        after, heap_after = rss_mb(proc.pid), heap_mb()
        print(f"cycles={args.cycles} (after {args.warmup} warm-up) rss before={before:.1f} MB after={after:.1f} MB "
              f"growth={after - before:.1f} MB ({1e3 * (after - before) / args.cycles:.2f} KB/cycle); "
              f"heap in use before={heap_before:.1f} MB after={heap_after:.1f} MB; time={time.time() - t0:.0f} s")
    finally:
        proc.terminate()
        proc.wait()


def compression(args):
    """Item 11: GET .../history of an N-step session, as a browser asks (br), as curl -compressed
    asks (gzip) and uncompressed: wall time and bytes on the wire, median of 5."""
    world = os.path.join(ROOT, "data", "worlds", "slippery")
    tmp = tempfile.mkdtemp(prefix="rulelab-bench-")
    out = os.path.join(tmp, "steps.dat")
    subprocess.run([args.rulelab, "simulate", "--symbols", os.path.join(world, "symbols.dat"), "--rules",
                    os.path.join(world, "rules.dat"), "--state", os.path.join(world, "state3.dat"), "--steps",
                    str(args.steps), "--noise", "none", "--episode-length", "3", "--seed", "7", "--out", out], check=True)
    proc, port = start(args.rulelab, [])
    try:
        with open(os.path.join(world, "symbols.dat")) as f:
            symbols = f.read()
        with open(out) as f:
            experiences = f.read()
        _, body = call(port, "POST", "/api/v1/sessions", {"world": {"kind": "data", "symbols": symbols, "experiences": experiences}})
        sid = json.loads(body)["id"]
        for done in range(0, args.steps, 10000):
            _, body = call(port, "POST", f"/api/v1/sessions/{sid}/steps", {"count": min(10000, args.steps - done)})
            job = json.loads(body)["job"]["id"]
            while json.loads(call(port, "GET", f"/api/v1/jobs/{job}")[1])["job"]["state"] in ("queued", "running"):
                time.sleep(0.2)
        for encoding in ("br", "gzip", "identity"):
            times, size = [], 0
            for _ in range(5):
                c = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
                t0 = time.time()
                c.request("GET", f"/api/v1/sessions/{sid}/history", headers={"Accept-Encoding": encoding})
                r = c.getresponse()
                size = len(r.read())
                times.append(time.time() - t0)
                c.close()
            times.sort()
            print(f"steps={args.steps} Accept-Encoding: {encoding}: {1e3 * times[2]:.0f} ms (median of 5), "
                  f"{size / 1e6:.2f} MB sent, Content-Encoding: {r.getheader('Content-Encoding') or 'none'}")
    finally:
        proc.terminate()
        proc.wait()


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--rulelab", default=os.path.join(ROOT, "build", "cli", "rulelab"))
    sub = p.add_subparsers(dest="mode", required=True)
    s = sub.add_parser("slow")
    s.add_argument("--slow", type=int, default=500)
    s.add_argument("--streams", type=int, default=200)
    c = sub.add_parser("cycles")
    c.add_argument("--cycles", type=int, default=10000)
    c.add_argument("--warmup", type=int, default=200)
    c.add_argument("--every", type=int, default=0, help="print RSS and heap every this many cycles")
    z = sub.add_parser("compression")
    z.add_argument("--steps", type=int, default=10000)
    args = p.parse_args()
    {"slow": slow, "cycles": cycles, "compression": compression}[args.mode](args)


if __name__ == "__main__":
    main()
