"""The error of a run's sub-steps in an optical network with short loops
(docs/optics.md, "Sub-steps"): the PRFPMI's CARM response (the laser's
frequency to REFL_I), measured in a run by `tf --measure` against the exact
response of `tf`, at 16 and 64 sub-steps. The inputs' first-order hold
takes sinc²(f/rate) off the magnitude for either; what is left is first
order in the sub-step (a quarter with four times as many)."""

import math
import os
import subprocess

import pytest

EXE = os.environ.get("E2ESIM_EXE", "e2esim")

PRFPMI = """<diagram name="p" rate="16384" duration="1">
  <include file="interferometers.xml"/>
  <block name="ifo" type="PRFPMI"/>
</diagram>"""


def response(path, f, substeps, measure):
    args = [EXE, "tf", str(path), "--in", "ifo.dnu", "--out", "ifo.REFL_I", "--fmin", str(f),
            "--fmax", str(f * 1.001), "--points", "2", "--set", f"ifo.substeps={substeps}",
            "--set", "ifo.phase_refl=97.47"]
    if measure:
        args += ["--measure", "--settle", "0.3", "--cycles", "40", "--amplitude", "1e-2"]
    r = subprocess.run(args, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    row = r.stdout.splitlines()[1].split(",")
    return complex(float(row[3]), float(row[4]))


@pytest.fixture(scope="module")
def errors(tmp_path_factory):
    path = tmp_path_factory.mktemp("sub") / "prfpmi.xml"
    path.write_text(PRFPMI)
    out = {}
    for f in (100.0, 1000.0):
        for n in (16, 64):
            ratio = response(path, f, n, True) / response(path, f, n, False)
            x = math.pi * f / 16384
            hold = (math.sin(x) / x) ** 2  # the inputs linear between samples
            out[(f, n)] = (abs(ratio) / hold - 1, math.degrees(math.atan2(ratio.imag, ratio.real)))
    return out


def test_the_sub_steps_error_is_first_order(errors):
    mag16, phase16 = errors[(100.0, 16)]
    mag64, phase64 = errors[(100.0, 64)]
    # Measured: −5.1e-4 and −1.3e-4 beside the hold; +0.075° and +0.025°.
    assert -8e-4 < mag16 < -3e-4 and -3e-4 < mag64 < 0
    assert 3 < mag16 / mag64 < 5
    assert 0.05 < phase16 < 0.1 and 0 < phase64 < 0.04
    # At 1 kHz: +0.75° and +0.24° (first order: phase ∝ f·h).
    assert 0.6 < errors[(1000.0, 16)][1] < 0.9 and 0.15 < errors[(1000.0, 64)][1] < 0.3
    # The magnitude beside the hold stays within 3e-3 at 1 kHz.
    for n in (16, 64):
        assert abs(errors[(1000.0, n)][0]) < 3e-3
