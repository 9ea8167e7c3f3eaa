"""The PRFPMI built from the box library's suspended optics
(examples/prfpmi_boxes.xml: the light crosses each optic's box through its
optical ports) is the PRFPMI of one box of components wired to six
suspensions by hand (examples/prfpmi_lock.xml): the same static fields and
the same closed-loop transfer functions of its four length loops, to 1e-9."""

import csv
import os
import subprocess

import numpy as np
import pytest

EXE = os.environ.get("E2ESIM_EXE", "e2esim")
SOURCE = os.environ.get("E2ESIM_SOURCE_DIR", ".")
MONOLITHIC = os.path.join(SOURCE, "examples", "prfpmi_lock.xml")
BOXED = os.path.join(SOURCE, "examples", "prfpmi_boxes.xml")


def cli(*args):
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def first_row(diagram, tmp_path):
    out = tmp_path / (os.path.basename(diagram) + ".csv")
    cli("run", diagram, "--duration", "0.001", "-o", out, "--quiet")
    rows = list(csv.reader(open(out)))
    return dict(zip(rows[0], map(float, rows[1])))


def test_the_static_fields_are_the_monolithic_boxs(tmp_path):
    a, b = first_row(MONOLITHIC, tmp_path), first_row(BOXED, tmp_path)
    assert a.keys() == b.keys()
    for name in ["AS_DC", "REFL_I", "REFL_Q", "POP_I", "POP_DC", "TRX", "TRY"]:
        assert a[name] != 0, name
        assert abs(a[name] - b[name]) <= 1e-9 * abs(a[name]), (name, a[name], b[name])


# Each loop from its actuator to its sensor, all four loops closed.
LOOPS = [
    ("DARM", "etmx.F_drive", "ifo.AS_DC", "etmx_force.in1", "as.P"),
    ("CARM", "ifo.dnu", "ifo.REFL_I", "laser.dnu", "refl.I"),
    ("PRCL", "prm.F_drive", "ifo.POP_I", "prm_force.in1", "pop.I"),
    ("MICH", "bs.F_drive", "ifo.REFL_Q", "bs_force.in1", "refl.Q"),
]


@pytest.mark.parametrize("loop", LOOPS, ids=[l[0] for l in LOOPS])
def test_the_loops_transfer_functions_are_the_monolithic_boxs(loop, tmp_path):
    _, in_a, out_a, in_b, out_b = loop
    h = []
    for diagram, i, o in [(MONOLITHIC, in_a, out_a), (BOXED, in_b, out_b)]:
        path = tmp_path / "tf.csv"
        cli("tf", diagram, "--in", i, "--out", o, "--fmin", "0.1", "--fmax", "5000", "-o", path)
        t = np.loadtxt(path, delimiter=",", skiprows=1)
        h.append((t[:, 0], t[:, 3] + 1j * t[:, 4]))
    assert np.array_equal(h[0][0], h[1][0])
    assert np.min(np.abs(h[0][1])) > 0
    assert np.max(np.abs(h[0][1] - h[1][1]) / np.abs(h[0][1])) < 1e-9
