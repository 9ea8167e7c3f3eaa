"""Advanced LIGO's dual-recycled Fabry–Perot Michelson (the DRFPMI box of
boxes/interferometers.xml) against an independent frequency-domain
solution of the same network (drfpmi_fd.py): its static fields, powers and
forces, its signal-recycling gain, and its DARM response with the
signal-recycling cavity's widening of DARM's line, to 1e-9."""

import csv
import os
import subprocess

import numpy as np
import pytest

import drfpmi_fd

EXE = os.environ.get("E2ESIM_EXE", "e2esim")

OUTPUTS = {
    "REFL9": "refl9", "REFL45": "refl45", "POP9": "pop9", "POP45": "pop45", "AS45": "as",
}
DC = {"REFL_DC": "refl9", "POP_DC": "pop9", "AS_DC": "as", "TRX": "trx", "TRY": "try"}
FORCES = ["prm", "bs", "srm", "itmx", "itmy", "etmx", "etmy"]


def cli(*args):
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def diagram(tmp_path, params="", probes=()):
    path = tmp_path / "drfpmi.xml"
    body = "".join(f'<probe name="{p}" signal="ifo.{p}"/>' for p in probes)
    path.write_text(
        '<diagram name="drfpmi" rate="16384" duration="0.001">'
        '<include file="interferometers.xml"/>'
        f'<block name="ifo" type="DRFPMI">{params}</block>{body}</diagram>'
    )
    return path


def first_row(path, tmp_path):
    out = tmp_path / "static.csv"
    cli("run", path, "-o", out, "--quiet")
    rows = list(csv.reader(open(out)))
    return dict(zip(rows[0], map(float, rows[1])))


@pytest.fixture(scope="module")
def fd():
    return drfpmi_fd.Solution()


def test_static_fields_are_the_frequency_domain_solution(fd, tmp_path):
    names = list(DC) + [f"{o}_{q}" for o in OUTPUTS for q in "IQ"] + [f"F_{m}" for m in FORCES]
    got = first_row(diagram(tmp_path, probes=names), tmp_path)
    for name, pd in DC.items():
        want = fd.power(pd)
        assert abs(got[name] - want) <= 1e-9 * want, (name, got[name], want)
    for name, pd in OUTPUTS.items():
        z = fd.beat(pd, 0.0)
        # Each RF signal to 1e-9 of the beats it is a sum of.
        scale = 2 * sum(abs(fd.field(s, pd)) ** 2 for s in fd.static)
        assert abs(got[name + "_I"] - z.real) <= 1e-9 * scale, (name, got[name + "_I"], z.real)
        assert abs(got[name + "_Q"] - z.imag) <= 1e-9 * scale, (name, got[name + "_Q"], z.imag)
    for m in FORCES:
        want = fd.force(m)
        assert abs(got["F_" + m] - want) <= 1e-9 * abs(want), (m, got["F_" + m], want)


def tf(path, tmp_path, i, o, fmin=1, fmax=5000, points=60, sets=()):
    out = tmp_path / "tf.csv"
    args = ["tf", path, "--in", i, "--out", o, "--fmin", fmin, "--fmax", fmax, "--points", points]
    for s in sets:
        args += ["--set", s]
    cli(*args, "-o", out)
    t = np.loadtxt(out, delimiter=",", skiprows=1)
    return t[:, 0], t[:, 3] + 1j * t[:, 4]


DARM = {"etmx": 1.0, "etmy": -1.0}


def darm_tf(path, tmp_path, out, sets=()):
    f, hx = tf(path, tmp_path, "ifo.x_etmx", out, sets=sets)
    _, hy = tf(path, tmp_path, "ifo.x_etmy", out, sets=sets)
    return f, hx - hy


def pole(f, h):
    """The frequency where |h| falls to 1/√2 of its value at the lowest f,
    interpolated on the log-spaced grid."""
    m = np.abs(h) / np.abs(h[0])
    k = np.argmax(m < 1 / np.sqrt(2))
    a, b = np.log(f[k - 1]), np.log(f[k])
    w = (m[k - 1] - 1 / np.sqrt(2)) / (m[k - 1] - m[k])
    return float(np.exp(a + w * (b - a)))


@pytest.mark.parametrize("out,pd,what", [("AS_DC", "as", "P"), ("AS45_Q", "as", "Q")])
def test_darm_response_is_the_frequency_domain_solution(fd, tmp_path, out, pd, what):
    f, h = darm_tf(diagram(tmp_path), tmp_path, "ifo." + out)
    want = np.array([fd.response(DARM, pd, what, x) for x in f])
    assert np.max(np.abs(h - want)) <= 1e-9 * np.max(np.abs(want)), np.max(np.abs(h - want) / np.abs(want))


def test_signal_recycling_widens_darms_line(fd, tmp_path):
    """Resonant sideband extraction: with the SRM a quarter wave from the
    carrier's resonance, DARM's pole moves from the arms' (T_srm = 1: no
    SRM) out by about (1 + r_srm)/(1 − r_srm); the signal-recycling gain
    (DARM's response with the SRM over that without, at each frequency)
    is the frequency-domain solution's to 1e-9."""
    path = diagram(tmp_path)
    f, h = darm_tf(path, tmp_path, "ifo.AS_DC")
    f0, h0 = darm_tf(path, tmp_path, "ifo.AS_DC", sets=["ifo.T_srm=1"])
    bare = drfpmi_fd.Solution(T_srm=1.0)
    gain = h / h0
    want = np.array([fd.response(DARM, "as", "P", x) / bare.response(DARM, "as", "P", x) for x in f])
    assert np.max(np.abs(gain - want) / np.abs(want)) <= 1e-9
    p_arm, p_rse = pole(f0, h0), pole(f, h)
    # The arm's pole, c/(4π·L)·(−ln r_itm·r_etm), 42.3 Hz (the DC readout's
    # response is not one pole: 2% above it), widened by (1 + r)/(1 − r).
    r_itm, r_etm = np.sqrt(1 - 0.014 - 3e-5), np.sqrt(1 - 5e-6 - 3e-5)
    closed = drfpmi_fd.C / (4 * np.pi * 3994.5) * -np.log(r_itm * r_etm)
    r = np.sqrt(1 - 0.35)
    print(f"DARM pole: {p_arm:.2f} Hz without the SRM ({closed:.2f} closed form), {p_rse:.1f} Hz with it")
    assert abs(p_arm / closed - 1) < 0.03, (p_arm, closed)
    assert abs(p_rse / (closed * (1 + r) / (1 - r)) - 1) < 0.1, (p_arm, p_rse)


DRMI = """<diagram name="drmi" rate="16384" duration="0.004">
  <block name="laser" type="Laser"/>
  <block name="eom1" type="Modulator"><param name="f_mod" value="{f1!r}"/> <param name="depth" value="0.2"/>
    <param name="accuracy" value="1e-4"/></block>
  <block name="eom2" type="Modulator"><param name="f_mod" value="{f2!r}"/> <param name="depth" value="0.2"/>
    <param name="accuracy" value="1e-4"/></block>
  <block name="refl45" type="Photodiode"><param name="f_demod" value="{f2!r}"/></block>
  <block name="refl9" type="Photodiode"><param name="f_demod" value="{f1!r}"/></block>
  <block name="prm" type="Mirror"><param name="T" value="0.03"/></block>
  <block name="pop9" type="Photodiode"><param name="f_demod" value="{f1!r}"/></block>
  <block name="pop45" type="Photodiode"><param name="f_demod" value="{f2!r}"/></block>
  <block name="prc" type="Space"><param name="length" value="52.8"/></block>
  <block name="bs" type="BeamSplitter"/>
  <block name="sx" type="Space"><param name="length" value="4.89"/></block>
  <block name="sy" type="Space"><param name="length" value="4.81"/></block>
  <block name="itmx" type="Mirror"><param name="T" value="0.014"/> <param name="loss" value="3e-5"/></block>
  <block name="itmy" type="Mirror"><param name="T" value="0.014"/> <param name="loss" value="3e-5"/></block>
  <block name="src" type="Space"><param name="length" value="51.1"/></block>
  <block name="srm" type="Mirror"><param name="T" value="0.35"/> <param name="offset" value="1.064e-6/4"/></block>
  <block name="as" type="Photodiode"><param name="f_demod" value="{f2!r}"/></block>
  <connect from="laser.out" to="eom1.in"/> <connect from="eom1.out" to="eom2.in"/>
  <connect from="eom2.out" to="refl45.out"/> <connect from="refl45.in" to="refl9.out"/>
  <connect from="refl9.in" to="prm.back"/> <connect from="prm.front" to="pop9.in"/>
  <connect from="pop9.out" to="pop45.in"/> <connect from="pop45.out" to="prc.a"/>
  <connect from="prc.b" to="bs.front1"/>
  <connect from="bs.back1" to="sx.a"/> <connect from="sx.b" to="itmx.back"/>
  <connect from="bs.front2" to="sy.a"/> <connect from="sy.b" to="itmy.back"/>
  <connect from="bs.back2" to="src.a"/> <connect from="src.b" to="srm.front"/>
  <connect from="srm.back" to="as.in"/>
  {moves}
  <probe name="AS_DC" signal="as.P"/> <probe name="POP_DC" signal="pop9.P"/>
  <probe name="REFL_DC" signal="refl9.P"/>
  <probe name="POP45_I" signal="pop45.I"/> <probe name="POP45_Q" signal="pop45.Q"/>
  <probe name="AS45_I" signal="as.I"/> <probe name="REFL9_Q" signal="refl9.Q"/>
</diagram>"""


def test_coupled_short_loops_step_to_the_static_solution(tmp_path):
    """The dual-recycled Michelson (the vertex without the arms): every loop
    of light shorter than the grid, the recycling cavities coupled through
    the beam splitter, nine frequencies, solved as steady at each sub-step.
    Lit at t = 0 it is the static solution; PRM, BS and SRM stepped by
    nanometres at 1 ms, the light settled 3 ms later (its storage time is
    ~15 µs) is the static solution at the new positions — each to 1e-9."""
    moves = {"prm": 0.7e-9, "bs": -1.3e-9, "srm": 2.1e-9}
    xml = "".join(
        f'<block name="{m}_step" type="Step"><param name="time" value="0.001"/>'
        f'<param name="after" value="{x!r}"/></block>'
        f'<connect from="{m}_step.out" to="{m}.x"/>'
        for m, x in moves.items()
    )
    p = drfpmi_fd.params()
    path = tmp_path / "drmi.xml"
    path.write_text(DRMI.format(f1=p["f1"], f2=p["f2"], moves=xml))
    out = tmp_path / "drmi.csv"
    cli("run", path, "-o", out, "--quiet")
    rows = list(csv.reader(open(out)))
    first = dict(zip(rows[0], map(float, rows[1])))
    last = dict(zip(rows[0], map(float, rows[-1])))
    for got, fd in [
        (first, drfpmi_fd.Solution(arms=False)),
        (last, drfpmi_fd.Solution(arms=False, **{"offset_" + m: x for m, x in moves.items()})),
    ]:
        for name, pd in [("AS_DC", "as"), ("POP_DC", "pop9"), ("REFL_DC", "refl9")]:
            assert abs(got[name] - fd.power(pd)) <= 1e-9 * fd.power(pd), (name, got[name], fd.power(pd))
        for name, pd, part in [("POP45_I", "pop45", "real"), ("POP45_Q", "pop45", "imag"),
                               ("AS45_I", "as", "real"), ("REFL9_Q", "refl9", "imag")]:
            want = getattr(fd.beat(pd, 0.0), part)
            scale = 2 * sum(abs(fd.field(s, pd)) ** 2 for s in fd.static)
            assert abs(got[name] - want) <= 1e-9 * scale, (name, got[name], want)
    assert abs(last["AS_DC"] / first["AS_DC"] - 1) > 1e-3  # the steps moved the light
