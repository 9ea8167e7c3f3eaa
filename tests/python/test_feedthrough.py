"""A continuous group with an algebraic member that reads a digital
controller (a spring's force and the controller's summed into a mirror's
F_x) is no algebraic loop: the group's feedthrough is taken output by
output (engine/model/Scheduler.h). Its modes and its run equal the loop
composed by hand from `linearize` of the plant alone and of the filter
alone."""

import csv
import json
import os
import subprocess

import numpy as np

EXE = os.environ.get("E2ESIM_EXE", "e2esim")

MIRROR = """
  <block name="m" type="RigidBody"><param name="preset" value="SOS"/></block>
  <block name="spring" type="Gain"><param name="k" value="-10"/></block>
  <block name="force" type="Sum"><param name="signs" value="+++"/></block>
  <block name="drive" type="Constant"><param name="value" value="1e-3"/></block>
  <connect from="m.x" to="spring.in"/>
  <connect from="spring.out" to="force.in1"/>
  <connect from="drive.out" to="force.in3"/>
  <connect from="force.out" to="m.F_x"/>
"""
FILTER = """
  <block name="damp" type="Filter"><param name="design" value='zpk([0],[30;30],6.28,"n")'/></block>
"""
LOOP = """
  <block name="dgain" type="Gain"><param name="k" value="-0.5"/></block>
  <connect from="m.x" to="damp.in"/>
  <connect from="damp.out" to="dgain.in"/>
  <connect from="dgain.out" to="force.in2"/>
  <probe name="x" signal="m.x"/>
"""


def diagram(path, body):
    path.write_text(f'<diagram rate="16384" duration="0.5">{body}</diagram>\n')
    return path


def cli(*args):
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def linearized(path, tmp_path, inp, out):
    cli("linearize", path, "--in", inp, "--out", out, "-o", tmp_path / "ss.json")
    j = json.load(open(tmp_path / "ss.json"))
    return [np.atleast_2d(np.array(j[k], dtype=float)) for k in "ABCD"]


def composed(tmp_path):
    """The closed loop x⁺ = A·x + B·u (u: the drive), y = m.x, from the
    plant's and the filter's own discrete systems."""
    a1, b1, c1, d1 = linearized(diagram(tmp_path / "plant.xml", MIRROR), tmp_path,
                                "force.in2", "m.x")
    a2, b2, c2, d2 = linearized(diagram(tmp_path / "filter.xml", FILTER), tmp_path,
                                "damp.in", "damp.out")
    assert not d1.any()  # the mirror's x does not read its force within a step
    k = -0.5
    a = np.block([[a1 + k * b1 @ d2 @ c1, k * b1 @ c2], [b2 @ c1, a2]])
    return a, b1, c1, a2.shape[0]


def test_the_false_loop_is_accepted_and_its_modes_are_the_composition(tmp_path):
    loop = diagram(tmp_path / "loop.xml", MIRROR + FILTER + LOOP)
    a, _, _, _ = composed(tmp_path)
    modes = json.loads(cli("modes", loop, "--json"))
    got = np.array([complex(*e["z"]) for e in modes["eigenvalues"]])
    want = np.linalg.eigvals(a)
    assert len(got) == len(want) == 8
    for z in want:
        assert np.min(np.abs(got - z)) < 1e-9, (z, got)


def test_its_run_is_the_composition_stepped_by_hand(tmp_path):
    loop = diagram(tmp_path / "loop.xml", MIRROR + FILTER + LOOP)
    out = tmp_path / "run.csv"
    cli("run", loop, "-o", out, "--quiet")
    rows = list(csv.reader(open(out)))
    x = np.array([float(r[rows[0].index("x")]) for r in rows[1:]])
    a, b1, c1, nc = composed(tmp_path)
    b = np.vstack([b1, np.zeros((nc, 1))]) * 1e-3
    c = np.hstack([c1, np.zeros((1, nc))])
    s = np.zeros((a.shape[0], 1))
    want = []
    for _ in range(len(x)):
        want.append((c @ s).item())
        s = a @ s + b
    want = np.array(want)
    scale = np.max(np.abs(want))
    assert scale > 1e-6  # it moved
    assert np.max(np.abs(x - want)) < 1e-9 * scale, np.max(np.abs(x - want)) / scale


def test_a_probe_on_the_coupling_makes_the_loop_real(tmp_path):
    # force.out read by a probe depends on the controller within the step,
    # and the controller on m.x: then the group is a block on a real loop,
    # and the refusal names it.
    loop = diagram(tmp_path / "probed.xml",
                   MIRROR + FILTER + LOOP + '<probe name="f" signal="force.out"/>')
    r = subprocess.run([EXE, "check", loop], capture_output=True, text=True)
    assert r.returncode == 2
    assert "algebraic loop" in r.stderr and "→ force.in2" in r.stderr, r.stderr
    assert "→ .force" not in r.stderr
    r = subprocess.run([EXE, "run", diagram(tmp_path / "cli.xml", MIRROR + FILTER + LOOP),
                        "--probe", "force.out", "--duration", "0.01"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "algebraic loop" in r.stderr, r.stderr
