"""What the page shows of every example: the whole hierarchy can be walked,
every block's type is known, the ports are those the engine builds, and the
warnings are check's, at their files and lines."""
import json
import os
import shutil
import subprocess
import urllib.parse

import pytest

from serving import EXE, SOURCE, Server


@pytest.fixture(scope="module")
def examples(tmp_path_factory):
    folder = tmp_path_factory.mktemp("serve") / "examples"
    shutil.copytree(os.path.join(SOURCE, "examples"), folder)
    s = Server(folder, diagram=None)
    yield s
    assert s.close() == 0


def level(server, name, at=""):
    status, body = server.get(
        f"/api/level?file={urllib.parse.quote(name)}&at={urllib.parse.quote(at)}")
    assert status == 200, (name, at, body)
    return json.loads(body)


DIAGRAMS = sorted(f for f in os.listdir(os.path.join(SOURCE, "examples")) if f.endswith(".xml"))


def test_the_folder_lists_every_diagram(examples):
    listed = json.loads(examples.get("/api/files")[1])
    assert [f for f in listed if "/" not in f] == DIAGRAMS
    assert "lib/filters.xml" in listed


@pytest.mark.parametrize("name", DIAGRAMS)
def test_every_level_of_every_example(examples, name):
    top = level(examples, name)
    assert top["errors"] == [], top["errors"]
    # check's warnings, the same words, each placed at its file and line.
    checked = subprocess.run([EXE, "check", name], cwd=examples.folder, capture_output=True,
                             text=True)
    assert checked.returncode == 0
    warnings = [w for w in checked.stderr.splitlines() if ": warning: " in w]
    assert [w["text"] for w in top["warnings"]] == warnings
    for w in top["warnings"]:
        file, line = w["text"].split(": warning: ")[0].rsplit(":", 1)
        assert int(line) == w["line"] and w["line"] > 0
        assert os.path.samefile(os.path.join(examples.folder, w["file"]),
                                os.path.join(examples.folder, file))
    # Every box instance entered, to the bottom; every block of a known kind.
    pending, seen = [""], 0
    while pending:
        at = pending.pop()
        view = level(examples, name, at)
        assert [c["at"] for c in view["breadcrumb"]][-1] == at
        for b in view["level"]["blocks"]:
            assert b["kind"] in ("primitive", "box"), (name, at, b["name"], b["type"])
            if b["kind"] == "box":
                pending.append(f"{at}.{b['name']}" if at else b["name"])
            seen += 1
    assert seen >= 1


def test_ports_are_the_engines(examples):
    # A Matrix's ports follow its rows: those of the built block, not a sample's.
    view = level(examples, "damped_los.xml", "sus.sus.osem")
    (u,) = [b for b in view["level"]["blocks"] if b["name"] == "U"]
    assert [p["name"] for p in u["inputs"]] == ["in1", "in2", "in3"]
    assert [p["name"] for p in u["outputs"]] == ["out1", "out2", "out3", "out4"]


def test_parameters_are_documented_by_their_comments(examples):
    # <param name="m" value="10.5"/>          <!-- kg --> in CoilDrivers
    view = level(examples, "damped_los.xml", "sus.sus")
    (coils,) = [b for b in view["level"]["blocks"] if b["name"] == "coils"]
    docs = {p["name"]: p["doc"] for p in coils["box_params"]}
    assert docs == {"m": "kg", "I_pitch": "kg·m²", "I_yaw": "kg·m²", "Rm": "m"}
    # Parameters without a comment on their line have none.
    (mirror,) = [b for b in view["level"]["blocks"] if b["name"] == "mirror"]
    assert all(p["doc"] == "" for p in mirror["params"])


BROKEN = {
    "malformed.xml": '<?xml version="1.0"?>\n<diagram name="m" duration="1">\n  <block name="a"\n</diagram>\n',
    "unknown_type.xml": ('<diagram name="u" duration="1">\n  <block name="a" type="Gian"/>\n'
                         '</diagram>\n'),
    "missing_include.xml": ('<diagram name="i" duration="1">\n  <include file="nothere.xml"/>\n'
                            '</diagram>\n'),
    "bad_value.xml": ('<diagram name="b" duration="1">\n  <block name="s" type="Sine">\n'
                      '    <param name="frequency" value="1/0"/>\n  </block>\n</diagram>\n'),
}


@pytest.mark.parametrize("name", sorted(BROKEN))
def test_a_bad_diagram_is_check_s_error_not_a_failure(examples, name):
    with open(os.path.join(examples.folder, name), "w") as f:
        f.write(BROKEN[name])
    view = level(examples, name)
    checked = subprocess.run([EXE, "check", name], cwd=examples.folder, capture_output=True,
                             text=True)
    assert checked.returncode == 2
    assert [e["text"] for e in view["errors"]] == [checked.stderr.strip()]
    assert view["errors"][0]["line"] > 0
    if "level" in view:  # what could be read is shown; an unknown type as such
        kinds = [b["kind"] for b in view["level"]["blocks"]]
        assert name != "unknown_type.xml" or kinds == ["unknown"]
    # The server goes on answering.
    assert examples.get("/api/catalogue")[0] == 200


def test_the_command_line_refuses_what_it_cannot_serve(tmp_path):
    def serve(*args):
        return subprocess.run([EXE, "serve", *args], cwd=tmp_path, capture_output=True, text=True,
                              timeout=30)
    (tmp_path / "notes.txt").write_text("x")
    for args, words in [(["nothere.xml"], "nothere.xml: no such file"),
                        (["../x.xml"], "outside the folder"),
                        (["notes.txt"], "not a diagram"),
                        (["--port", "70000"], "--port")]:
        r = serve(*args)
        assert r.returncode == 2, (args, r.stderr)
        assert words in r.stderr and r.stderr.count("\n") == 1, (args, r.stderr)
        assert r.stdout == ""
