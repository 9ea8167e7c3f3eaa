"""examples/drfpmi_lock.xml: the dual-recycled interferometer built from the
box library's suspended optics, locked by its five length loops on seismic
ground. Its light at t = 0 is the frequency-domain solution's (the DRFPMI's,
tests/python/drfpmi_fd.py) and its operating-point parameters are that
light's; `e2esim loop` gives each loop's unity gain and margin with the
other four closed and the whole closed loop stable; over 60 s every loop's
error signal stays within the bounds below."""

import csv
import json
import os
import re
import subprocess

import numpy as np
import pytest

import drfpmi_fd

EXE = os.environ.get("E2ESIM_EXE", "e2esim")
SOURCE = os.environ.get("E2ESIM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
EXAMPLE = os.path.join(SOURCE, "examples", "drfpmi_lock.xml")


def cli(*args):
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def param(name):
    m = re.search(rf'<param name="{name}" value="([^"]+)"', open(EXAMPLE).read())
    return float(m.group(1))


def test_the_light_at_the_start_is_the_operating_point(tmp_path):
    out = tmp_path / "start.csv"
    light = {m: f"{m}.F_light" for m in ["prm", "bs", "srm"]}
    light.update({f"{o}{a}": f"arm{a}.F_light_{o}" for o in ["itm", "etm"] for a in "xy"})
    cli("run", EXAMPLE, "--duration", "0.001", "--quiet", "-o", out, "--probe", *light.values())
    rows = list(csv.reader(open(out)))
    got = dict(zip(rows[0], map(float, rows[1])))
    fd = drfpmi_fd.Solution()
    for name, pd in [("AS_DC", "as"), ("POP_DC", "pop9"), ("TRX", "trx"), ("TRY", "try")]:
        assert abs(got[name] - fd.power(pd)) <= 1e-9 * fd.power(pd), name
    assert abs(param("P_as") - got["AS_DC"]) <= 1e-7 * got["AS_DC"]
    for m, probe in light.items():
        force = got[probe]
        assert abs(force - fd.force(m)) <= 1e-9 * abs(force), m
        assert abs(param("F_" + m) - force) <= 1e-7 * abs(force), m


# Each loop opened at its filter's input, the other four closed: the unity-
# gain frequency (Hz) within the range and its phase margin at least.
LOOPS = {
    "darm.in": (35, 45, 80),
    "carm.in": (450, 550, 60),
    "prcl.in": (34, 44, 50),
    "mich.in": (27, 36, 45),
    "srcl.in": (19, 25, 40),
}


@pytest.mark.parametrize("point", list(LOOPS))
def test_each_loop_has_its_unity_gain_and_margin(point):
    lo, hi, margin = LOOPS[point]
    r = json.loads(cli("loop", EXAMPLE, "--open", point, "--fmin", "10", "--fmax", "3000",
                       "--points", "200", "--json"))
    assert r["closed_loop"] == "stable", r
    ugf = [u for u in r["unity_gain"] if lo <= u["f_hz"] <= hi]
    assert len(ugf) == 1 and len(r["unity_gain"]) == 1, r["unity_gain"]
    assert ugf[0]["phase_margin_deg"] >= margin, ugf[0]
    for g in r["phase_crossover"]:
        if g["f_hz"] > hi:
            assert g["gain_margin_db"] >= 6, g


def test_it_holds_its_lock_for_60_s_on_seismic_ground(tmp_path):
    out = tmp_path / "lock.csv"
    cli("run", EXAMPLE, "--duration", "60", "--quiet", "-o", out)
    t = np.genfromtxt(out, delimiter=",", names=True)
    after = t["t"] >= 0.1  # the loops take out the RF offsets the DARM offset makes
    p_as = param("P_as")
    # DARM: the dark port's power within 10% of its operating point's
    # (measured 5%; 18 of its 24.3 mW are the 45 MHz sidebands).
    assert np.max(np.abs(t["DARM_ERR"][after])) < 0.1 * p_as
    # CARM: REFL9_I within 0.1 W (measured 0.047 W: 1e-11 m of CARM).
    assert np.max(np.abs(t["REFL9_I"][after])) < 0.1
    # PRCL, MICH, SRCL (m, the input matrix's estimates): within 10 pm
    # (measured 3.2 pm), from RF offsets of 40 to 90 pm at the start.
    for dof in ["PRCL", "MICH", "SRCL"]:
        assert np.max(np.abs(t[dof][after])) < 1e-11, dof
    # The light: the arms' and the recycling cavity's power within 4% of
    # the operating point's (measured −2.1%).
    for name in ["TRX", "TRY", "POP_DC"]:
        x = t[name]
        assert np.max(np.abs(x / x[0] - 1)) < 0.04, name
    # And the ground moved: 60 s of NLNM ground moved the test masses by
    # tens of nanometres, the laser's frequency by kilohertz.
    assert np.ptp(t["x_etmx"]) > 1e-8
    assert np.ptp(t["dnu"]) > 1e3
