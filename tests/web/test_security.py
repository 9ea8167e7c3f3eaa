"""e2esim serve refuses what it must (docs/web.md, "Safe by default"): a
request without its token, for another host, from or to another address
than loopback, and any file outside the folder it was started in."""
import http.client
import json
import os
import socket
import time
import urllib.parse

import pytest

from serving import Server


@pytest.fixture
def server(tmp_path):
    s = Server(tmp_path)
    yield s
    assert s.close() == 0  # ends cleanly on SIGTERM


def test_the_token_is_needed(server):
    assert server.get("/", token=False)[0] == 403
    assert server.get("/api/catalogue", token=False)[0] == 403
    assert server.get("/app.js", token=False)[0] == 403
    assert server.get("/api/catalogue", {"X-E2esim-Token": "0" * 48})[0] == 403
    assert server.get("/api/catalogue", {"X-E2esim-Token": server.token[:-1]})[0] == 403
    assert server.get(f"/?token={server.token}x", token=False)[0] == 403
    # The printed address opens the page; the page's cookie is the token.
    status, page = server.get(f"/?token={server.token}&file=arm_lock.xml", token=False)
    assert status == 200 and '<script type="module" src="/app.js?v=' in page
    assert server.get("/app.js", {"Cookie": f"e2esim_token={server.token}"}, token=False)[0] == 200
    assert server.get("/app.js", {"Cookie": "e2esim_token=nope"}, token=False)[0] == 403
    # Two servers never share a token.
    assert len(set(server.token)) > 4


def test_another_host_is_refused(server):
    # A page of another site that resolves its name to 127.0.0.1 (DNS
    # rebinding) sends its own Host.
    assert server.get("/api/catalogue", {"Host": f"evil.example:{server.port}"})[0] == 403
    assert server.get("/api/catalogue", {"Host": f"127.0.0.1:{server.port + 1}"})[0] == 403
    assert server.get("/api/catalogue", {"Host": f"localhost:{server.port}"})[0] == 200


def _listening_addresses(pid):
    """The addresses the process `pid` listens on (its sockets' inodes
    looked up in /proc/net/tcp and tcp6)."""
    inodes = set()
    for fd in os.listdir(f"/proc/{pid}/fd"):
        try:
            target = os.readlink(f"/proc/{pid}/fd/{fd}")
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    found = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        if not os.path.exists(table):
            continue
        with open(table) as f:
            next(f)
            for row in f:
                cells = row.split()
                if cells[3] == "0A" and cells[9] in inodes:  # LISTEN, its own
                    found.append(cells[1])
    return found


def _outside_address():
    """An address of this machine other than loopback, if it has one."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        try:
            s.connect(("10.255.255.255", 1))
            address = s.getsockname()[0]
        except OSError:
            return None
    return None if address.startswith("127.") else address


def test_it_listens_on_loopback_only(server):
    # 127.0.0.1 at its port, and nothing else.
    assert _listening_addresses(server.process.pid) == [f"0100007F:{server.port:04X}"]
    outside = _outside_address()
    if outside:
        with pytest.raises(ConnectionRefusedError):
            socket.create_connection((outside, server.port), timeout=5).close()


def test_only_files_under_the_folder(server, tmp_path):
    secret = tmp_path.parent / f"{tmp_path.name}-secret.xml"
    secret.write_text(open(tmp_path / "arm_lock.xml").read())
    (tmp_path / "link.xml").symlink_to(secret)
    (tmp_path / "notes.txt").write_text("not a diagram")
    names = ["../" + secret.name, str(secret), "link.xml", "%2e%2e/" + secret.name,
             "sub/../../" + secret.name, "/etc/passwd", "notes.txt"]
    for name in names:
        status, body = server.get("/api/level?file=" + urllib.parse.quote(name, safe="%/"))
        assert status == 403, (name, body)
        assert "error" in body
    assert server.get("/api/level?file=arm_lock.xml")[0] == 200
    # Files are listed, read, edited, saved and run only inside.
    listed = json.loads(server.get("/api/files")[1])
    assert listed == ["arm_cavity.xml", "arm_lock.xml"], listed  # not link.xml, leading out
    target = {"file": "../" + secret.name, "box": "", "block": "servo", "param": "gain"}
    status, body = server.post("/api/param", {"diagram": "arm_lock.xml", "target": target,
                                              "value": "1"})
    assert status == 403 and "outside the folder" in body["error"]
    # The box library of the project is read (to enter its boxes) but never
    # written: suspension.xml is not under the folder.
    status, view = server.get("/api/level?file=arm_lock.xml&at=arm.itm")
    assert status == 200
    shown = json.loads(view)["level"]["where"]["file"]
    assert shown.startswith("/") and shown.endswith("suspension.xml")
    target = {"file": shown, "box": "SuspensionLOS", "block": "", "param": "g_x"}
    status, body = server.post("/api/param", {"diagram": "arm_lock.xml", "target": target,
                                              "value": "1"})
    assert status == 403 and "outside the folder" in body["error"], body
    status, body = server.post("/api/run", {"diagram": str(secret), "duration": 1})
    assert status == 403
    status, body = server.post("/api/run", {"diagram": "/bin/sh", "duration": 1})
    assert status == 403
    for name in ["../" + secret.name, "/etc/passwd", "notes.txt", "arm_lock.xml"]:
        status, body = server.get("/api/result?file=" + urllib.parse.quote(name, safe="/"))
        assert status == 403, (name, body)
    assert open(secret).read() == open(tmp_path / "arm_lock.xml").read()


def test_bad_requests_are_answered_not_crashed(server):
    for body in ["", "{", "[]", '{"diagram": 3}', '{"diagram": "arm_lock.xml"}']:
        conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=10)
        conn.request("POST", "/api/param", body=body,
                     headers={"X-E2esim-Token": server.token, "Content-Type": "application/json"})
        r = conn.getresponse()
        assert r.status == 400, body
        assert "error" in r.read().decode()
        conn.close()
    assert server.get("/api/level?file=arm_lock.xml&at=nothere")[0] == 400
    assert server.get("/api/run?since=x")[0] == 400
    assert server.post("/api/run", {"diagram": "arm_lock.xml", "duration": -1})[0] == 400
    assert server.get("/nothere")[0] == 404


def test_it_ends_on_sigterm_at_once_however_soon(tmp_path):
    # Even a signal that comes as the server starts to listen ends it.
    for i in range(10):
        folder = tmp_path / str(i)
        folder.mkdir()
        s = Server(folder)
        start = time.monotonic()
        assert s.close() == 0
        assert time.monotonic() - start < 5
