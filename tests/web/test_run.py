"""A run started from the page ends when asked (Stop), with e2esim run's
own message, and is never left behind when the server ends."""
import json
import os
import time

from serving import Server


def poll(server, until, limit=60):
    end = time.monotonic() + limit
    while time.monotonic() < end:
        status, body = server.get("/api/run?since=0")
        assert status == 200
        s = json.loads(body)
        if until(s):
            return s
        time.sleep(0.05)
    raise AssertionError(f"run status never reached: {s}")


def test_stop_ends_a_run_with_its_message(tmp_path):
    server = Server(tmp_path)
    try:
        assert server.post("/api/run", {"diagram": "arm_lock.xml", "duration": 3600})[0] == 200
        running = poll(server, lambda s: s["state"] == "running" and s["rows"] > 10)
        assert running["columns"][0] == "t"
        assert server.post("/api/stop", {})[0] == 200
        start = time.monotonic()
        ended = poll(server, lambda s: s["state"] != "running", limit=10)
        assert time.monotonic() - start < 5
        assert ended["state"] == "failed" and ended["status"] != 0
        assert "SIGTERM" in ended["stderr"], ended["stderr"]
        # What came before the stop stays, in time order.
        t = [r[0] for r in ended["data"]]
        assert t == sorted(t) and len(t) > 10
    finally:
        assert server.close() == 0


def test_the_server_ending_ends_its_run(tmp_path):
    server = Server(tmp_path)
    assert server.post("/api/run", {"diagram": "arm_lock.xml", "duration": 3600})[0] == 200
    poll(server, lambda s: s["state"] == "running" and s["rows"] > 0)
    children = [p for p in os.listdir("/proc") if p.isdigit()
                and _parent(p) == server.process.pid]
    assert children
    assert server.close() == 0
    for p in children:  # gone: neither left running nor a zombie
        assert not os.path.exists(f"/proc/{p}"), (p, _state(p))


def _parent(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return int(f.read().rsplit(")", 1)[1].split()[1])
    except OSError:
        return -1


def _state(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0]
    except OSError:
        return ""
