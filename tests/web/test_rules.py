"""The server's own rules (docs/web.md, "Safe by default"), each case an
attack on the HTTP surface found once: requests from other pages, files a
diagram names outside the folder, HDF5 files that point elsewhere, edits
that would break the XML, saves that change a file's mode or leave debris,
special files, slow and oversized clients, the end while a command runs,
and numbers passed on exactly."""
import http.client
import json
import os
import resource
import signal
import socket
import stat
import subprocess
import threading
import time

import h5py
import numpy as np
import pytest

from serving import Server


@pytest.fixture
def server(tmp_path):
    s = Server(tmp_path)
    yield s
    assert s.close() == 0


def _request(server, method, path, body=b"", headers=None):
    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=20)
    conn.request(method, path, body=body, headers=headers or {})
    r = conn.getresponse()
    out = r.status, r.read().decode(errors="replace")
    conn.close()
    return out


def _param(value="2.5e-3"):
    return {"diagram": "arm_lock.xml", "value": value,
            "target": {"file": "arm_lock.xml", "box": "", "block": "", "param": "offset"}}


def test_another_page_changes_nothing(server, tmp_path):
    before = (tmp_path / "arm_lock.xml").read_text()
    body = json.dumps(_param()).encode()
    ours = {"X-E2esim-Token": server.token, "Content-Type": "application/json"}
    other = f"http://127.0.0.1:{server.port + 1}"
    for headers in [
        {**ours, "Origin": other},                       # another port of this host
        {**ours, "Origin": "http://evil.example"},
        {**ours, "Sec-Fetch-Site": "same-site"},         # what a browser says for another port
        {**ours, "Sec-Fetch-Site": "cross-site"},
        # The cookie a browser sends to every port of 127.0.0.1 is not the API's token.
        {"Cookie": f"e2esim_token={server.token}", "Content-Type": "application/json"},
        {"X-E2esim-Token": server.token, "Content-Type": "text/plain"},  # a "simple" request
        {"X-E2esim-Token": server.token},
    ]:
        for path in ["/api/param", "/api/save", "/api/run"]:
            status, text = _request(server, "POST", path, body, headers)
            assert status in (403, 415), (headers, path, status, text)
            assert "error" in json.loads(text)
    # Nor read.
    for headers in [{"X-E2esim-Token": server.token, "Origin": other},
                    {"X-E2esim-Token": server.token, "Sec-Fetch-Site": "same-site"},
                    {"Cookie": f"e2esim_token={server.token}"}]:
        assert _request(server, "GET", "/api/level?file=arm_lock.xml", b"", headers)[0] == 403
    # The page itself with its own origin may.
    status, _ = _request(server, "POST", "/api/param", body,
                         {**ours, "Origin": f"http://127.0.0.1:{server.port}",
                          "Sec-Fetch-Site": "same-origin"})
    assert status == 200
    assert server.post("/api/revert", {})[0] == 200
    assert (tmp_path / "arm_lock.xml").read_text() == before
    status, text = _request(server, "GET", "/", b"", {"Cookie": f"e2esim_token={server.token}"})
    assert status == 200
    # Not to be framed by another page.
    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=20)
    conn.request("GET", f"/?token={server.token}")
    r = conn.getresponse()
    assert r.getheader("X-Frame-Options") == "DENY"
    assert "frame-ancestors 'none'" in r.getheader("Content-Security-Policy")
    conn.close()


def test_files_a_diagram_names_outside_are_not_read(server, tmp_path):
    secret = tmp_path.parent / f"{tmp_path.name}-secret.csv"
    secret.write_text("t,x\nroot:x:0:0:the-secret-line\n")
    (tmp_path / "inc.xml").write_text(
        f'<diagram rate="1024" duration="1">\n  <include file="{secret}"/>\n</diagram>\n')
    (tmp_path / "src.xml").write_text(
        '<diagram rate="1024" duration="1">\n'
        f'  <block name="s" type="FileSource"><param name="file" value="{secret}"/>'
        '<param name="column" value="x"/></block>\n</diagram>\n')
    for name in ["inc.xml", "src.xml"]:
        status, text = server.get(f"/api/level?file={name}")
        assert "the-secret-line" not in text and "root:x" not in text, text
        assert "outside the folders files are read from" in text, text
        # The commands the server runs are confined alike.
        assert server.post("/api/run", {"diagram": name, "duration": 0.01})[0] == 200
        for _ in range(200):
            status, run = server.get("/api/run")
            if json.loads(run)["state"] != "running":
                break
            time.sleep(0.05)
        run = json.loads(run)
        assert run["state"] == "failed" and "outside the folders" in run["stderr"], run
        assert "the-secret-line" not in run["stderr"]


def test_hdf5_results_are_read_without_external_data(server, tmp_path):
    outside = tmp_path.parent / f"{tmp_path.name}-outside.h5"
    with h5py.File(outside, "w") as f:
        d = f.create_dataset("x", data=np.arange(64.0) + 1000)
        d.attrs["dx"] = 1 / 1024
    raw = tmp_path.parent / f"{tmp_path.name}-raw.bin"
    (np.arange(64.0) + 2000).tofile(raw)
    with h5py.File(tmp_path / "links.h5", "w") as f:
        f["x"] = h5py.ExternalLink(str(outside), "/x")
    with h5py.File(tmp_path / "external.h5", "w") as f:
        d = f.create_dataset("x", shape=(64,), dtype="<f8", external=[(str(raw), 0, 64 * 8)])
        d.attrs["dx"] = 1 / 1024
    layout = h5py.VirtualLayout(shape=(64,), dtype="f8")
    layout[:] = h5py.VirtualSource(str(outside), "x", shape=(64,))
    with h5py.File(tmp_path / "virtual.h5", "w") as f:
        f.create_virtual_dataset("x", layout).attrs["dx"] = 1 / 1024
    for name in ["links.h5", "external.h5", "virtual.h5"]:
        status, text = server.get(f"/api/result?file={name}")
        assert status == 400, (name, status, text)
        assert "1000" not in text and "2000" not in text
    with h5py.File(tmp_path / "plain.h5", "w") as f:
        f.create_dataset("x", data=np.arange(64.0)).attrs["dx"] = 1 / 1024
    status, text = server.get("/api/result?file=plain.h5")
    assert status == 200 and json.loads(text)["data"][3][1] == 3.0


def test_only_diagrams_are_edited(server, tmp_path):
    (tmp_path / "notes.txt").write_text('<diagram><param name="offset" value="1"/></diagram>\n')
    body = _param()
    body["target"]["file"] = "notes.txt"
    status, reply = server.post("/api/param", body)
    assert status == 403 and "not a diagram" in reply["error"]
    assert server.post("/api/save", {})[0] == 200
    assert (tmp_path / "notes.txt").read_text().endswith('value="1"/></diagram>\n')


def test_an_edit_never_leaves_malformed_xml(server, tmp_path):
    text = (tmp_path / "arm_lock.xml").read_text()
    at = text.index("<probe ")
    end = text.index("/>", at)
    name = text[at:end].split('name="')[1].split('"')[0]
    # A probe with a comment inside that holds the end tag.
    changed = text[:end] + "><!-- not </probe> here --></probe>" + text[end + 2:]
    (tmp_path / "arm_lock.xml").write_text(changed)
    status, _ = server.post("/api/probe", {"diagram": "arm_lock.xml", "file": "arm_lock.xml",
                                           "box": "", "action": "remove", "name": name})
    assert status == 200
    assert server.post("/api/save", {})[0] == 200
    saved = (tmp_path / "arm_lock.xml").read_text()
    assert f'name="{name}"' not in saved and "not </probe> here" not in saved
    import xml.dom.minidom
    xml.dom.minidom.parseString(saved)  # well-formed


def test_saves_keep_the_mode(server, tmp_path):
    os.chmod(tmp_path / "arm_lock.xml", 0o600)
    assert server.post("/api/param", _param())[0] == 200
    assert server.post("/api/save", {})[0] == 200
    assert stat.S_IMODE(os.stat(tmp_path / "arm_lock.xml").st_mode) == 0o600
    assert 'value="2.5e-3"' in (tmp_path / "arm_lock.xml").read_text()


def test_a_failed_save_leaves_nothing_behind(tmp_path):
    # Files larger than the limit cannot be written (as on a full disk).
    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (1024, 1024))
    s = Server(tmp_path, preexec=limit)
    try:
        before = (tmp_path / "arm_lock.xml").read_text()
        assert len(before) > 1024
        assert s.post("/api/param", _param())[0] == 200
        status, reply = s.post("/api/save", {})
        assert status == 500 and "the file is as it was" in reply["error"], reply
        assert sorted(os.listdir(tmp_path)) == ["arm_cavity.xml", "arm_lock.xml"]
        assert (tmp_path / "arm_lock.xml").read_text() == before
    finally:
        assert s.close() == 0


def test_special_files_are_refused(server, tmp_path):
    os.mkfifo(tmp_path / "fifo.xml")
    body = _param()
    body["target"]["file"] = "fifo.xml"
    start = time.monotonic()
    assert server.post("/api/param", body)[0] in (403, 404)
    assert server.get("/api/level?file=fifo.xml")[0] in (403, 404)
    (tmp_path / "inc.xml").write_text(
        '<diagram rate="1024" duration="1">\n  <include file="fifo.xml"/>\n</diagram>\n')
    status, text = server.get("/api/level?file=inc.xml")
    assert status == 200 and "is not a regular file" in json.loads(text)["errors"][0]["message"]
    assert time.monotonic() - start < 10
    assert server.get("/api/level?file=arm_lock.xml")[0] == 200  # the editor is not held


def test_slow_clients_do_not_starve_the_page(server):
    stop = threading.Event()
    sockets = []
    for _ in range(40):
        s = socket.create_connection(("127.0.0.1", server.port), timeout=5)
        s.sendall(b"GET /api/files HTTP/1.1\r\n")
        sockets.append(s)

    def trickle():  # a header byte a second, never the end of the headers
        while not stop.wait(1):
            for s in sockets:
                try:
                    s.sendall(b"X")
                except OSError:
                    pass
    t = threading.Thread(target=trickle)
    t.start()
    try:
        time.sleep(1.5)
        start = time.monotonic()
        status, _ = server.get("/api/files")
        assert status == 200 and time.monotonic() - start < 3
    finally:
        stop.set()
        t.join()
        for s in sockets:
            s.close()


def _peak_kib(pid):
    return int(open(f"/proc/{pid}/status").read().split("VmHWM:")[1].split()[0])


def test_a_chunked_body_is_bounded(server):
    # Refused before its body is read, and the connection closed: the
    # server reads none of the 40 MiB (its peak memory barely moves; it
    # once read them all, and a reader of 2.6 GiB was possible).
    before = _peak_kib(server.process.pid)
    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=20)
    sent = [0]

    def chunks():
        for _ in range(40):
            sent[0] += 1
            yield b"[" * (1 << 20)
    try:
        conn.request("POST", "/api/param", body=chunks(), encode_chunked=True,
                     headers={"X-E2esim-Token": server.token, "Content-Type": "application/json",
                              "Transfer-Encoding": "chunked"})
        assert conn.getresponse().status == 411
    except (BrokenPipeError, ConnectionResetError):
        pass  # refused and closed while it was still sending
    conn.close()
    assert sent[0] < 40, sent[0]  # the server stopped taking it
    grown = _peak_kib(server.process.pid) - before
    assert grown < 20 * 1024, grown  # KiB
    # A declared length over the limit: answered 413 from the headers alone
    # (the body is never waited for).
    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=20)
    conn.putrequest("POST", "/api/param")
    for k, v in {"X-E2esim-Token": server.token, "Content-Type": "application/json",
                 "Content-Length": str(2 << 20)}.items():
        conn.putheader(k, v)
    conn.endheaders()
    assert conn.getresponse().status == 413
    conn.close()
    assert server.get("/api/files")[0] == 200  # and goes on serving


def test_a_body_that_is_not_json_is_a_400_with_its_reason(server):
    for body in [b"not json", b'{"diagram": "\xff\xfe"}', b"\xff" * 10]:
        status, text = _request(server, "POST", "/api/param", body,
                                {"X-E2esim-Token": server.token,
                                 "Content-Type": "application/json"})
        assert status == 400 and json.loads(text)["error"], (body, status, text)


def test_numbers_are_passed_on_exactly(server):
    for fmin in [1.5e-6, 1e-7]:
        status, reply = server.post("/api/analysis", {
            "kind": "tf", "diagram": "arm_lock.xml", "in": "arm.force_etm",
            "out": "arm.length", "fmin": fmin, "fmax": 10})
        assert status == 200, reply
        assert reply["data"][0][0] == pytest.approx(fmin, rel=1e-12)


def test_sigterm_ends_the_server_while_a_command_runs(tmp_path):
    # A diagram whose modes take long: many mirrors.
    blocks = "".join(f'  <block name="m{i}" type="RigidBody"><param name="preset" value="SOS"/>'
                     "</block>\n" for i in range(400))
    (tmp_path / "big.xml").write_text(f'<diagram rate="16384" duration="1">\n{blocks}</diagram>\n')
    s = Server(tmp_path, diagram="big.xml")
    answers = []
    t = threading.Thread(target=lambda: answers.append(
        s.post("/api/analysis", {"kind": "modes", "diagram": "big.xml"})))
    t.start()
    time.sleep(1.0)
    start = time.monotonic()
    assert s.close() == 0
    assert time.monotonic() - start < 5
    t.join(timeout=20)


def test_the_page_files_are_compressed_once_and_cached_by_their_hash(server):
    import gzip
    import re
    status, page = server.get(f"/?token={server.token}", token=False)
    assert status == 200
    names = dict(re.findall(r'"/(app\.js|app\.css)\?v=([0-9a-f]{16})"', page))
    assert set(names) == {"app.js", "app.css"}, page[:400]
    plain = {}
    for name, digest in names.items():
        conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=20)
        conn.request("GET", f"/{name}?v={digest}", headers={
            "Cookie": f"e2esim_token={server.token}", "Accept-Encoding": "br, gzip, deflate"})
        r = conn.getresponse()
        body = r.read()
        # One encoding, the server's own gzip — never compressed again on top.
        assert r.getheader("Content-Encoding") == "gzip"
        assert len(r.msg.get_all("Content-Encoding")) == 1
        assert r.getheader("Cache-Control") == "private, max-age=31536000, immutable"
        assert r.getheader("ETag") == f'"{digest}"'
        conn.close()
        conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=20)
        conn.request("GET", f"/{name}", headers={"Cookie": f"e2esim_token={server.token}"})
        r = conn.getresponse()
        plain[name] = r.read()
        assert r.getheader("Content-Encoding") is None
        assert r.getheader("Cache-Control") == "no-cache"  # not named by its hash
        conn.close()
        assert gzip.decompress(body) == plain[name]
    assert b"elk" in plain["app.js"].lower() or len(plain["app.js"]) > 100000
    # The API is never cached.
    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=20)
    conn.request("GET", "/api/files", headers={"X-E2esim-Token": server.token,
                                               "Accept-Encoding": "br, gzip"})
    r = conn.getresponse()
    r.read()
    assert r.getheader("Cache-Control") == "no-store"
    conn.close()
