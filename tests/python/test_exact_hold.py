"""The exact hold of badly scaled and high-order continuous systems
(engine/core/Continuous.h, ZeroOrderHold): Butterworth low-passes of orders
2–12 at corners from 0.01 to 0.4 × Nyquist as TransferFunctions (num/den and
zeros/poles), at 256–65536 Hz, against a 50-digit exact hold written here
(mpmath): the step response (a held step is exact: the continuous step
response at the samples, from the poles and residues), the modes (e^{pT})
and tf (the held system's response, Σ r·(e^{pT} − 1)/p / (z − e^{pT})), each
within 1e-9; non-normal StateSpaces whose eigenvectors have condition
1e2 to 1e12 against a 50-digit matrix exponential — held to 1e-9 or refused,
never wrong; and a pole at 1e300 rad/s."""

import json
import os
import subprocess

import mpmath as mp
import numpy as np
import pytest
import scipy.signal as sg

EXE = os.environ.get("E2ESIM_EXE", "e2esim")
mp.mp.dps = 50


def cli(*args):
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def num(x):
    return f"{x:.17g}"


def butterworth(path, rate, order, fc, form):
    _, p, k = sg.butter(order, 2 * np.pi * fc, analog=True, output="zpk")
    if form == "zpk":
        roots = " ".join(num(x.real) + (f"{x.imag:+.17g}i" if x.imag else "") for x in p)
        h = f'<param name="poles" value="{roots}"/><param name="gain" value="{num(k)}"/>'
        poles = [mp.mpc(complex(float(num(x.real)), float(num(x.imag)))) for x in p]
        gain = mp.mpf(float(num(k)))
    else:
        a = np.real(np.poly(p))
        h = (f'<param name="num" value="{num(k)}"/>'
             f'<param name="den" value="{" ".join(num(x) for x in a)}"/>')
        # The system the coefficients (rounded to double) define: its poles
        # in 50 digits.
        poles = mp.polyroots([mp.mpf(float(num(x))) for x in a], maxsteps=400, extraprec=400)
        gain = mp.mpf(float(num(k)))
    path.write_text(f"""<diagram name="bw" rate="{rate}" duration="1">
  <block name="one" type="Constant"><param name="value" value="1"/></block>
  <block name="h" type="TransferFunction">{h}</block>
  <connect from="one.out" to="h.in"/><probe name="y" signal="h.out"/></diagram>""")
    residues = [gain / mp.fprod([q - r for r in poles if r is not q]) for q in poles]
    return poles, residues, gain / mp.fprod([-q for q in poles])


CASES = [(rate, order, frac, form) for rate in [256, 16384, 65536] for order in [2, 6, 8, 12]
         for frac in [0.01, 0.1, 0.4] for form in ["zpk", "den"]]


@pytest.mark.parametrize("rate,order,frac,form", CASES)
def test_butterworth_step_modes_and_tf_are_the_exact_hold(tmp_path, rate, order, frac, form):
    d = tmp_path / "bw.xml"
    fc = frac * rate / 2
    poles, residues, dc = butterworth(d, rate, order, fc, form)
    T = mp.mpf(1) / rate
    steps = int(min(4000, 30 * rate / fc))
    cli("run", d, "--duration", steps / rate, "-o", tmp_path / "y.csv", "--quiet")
    y = np.loadtxt(tmp_path / "y.csv", delimiter=",", skiprows=1)[:, 1]
    exact = np.array([float(mp.re(dc + mp.fsum(r / q * mp.exp(q * n * T)
                                                for r, q in zip(residues, poles))))
                      for n in range(len(y))])
    assert np.max(np.abs(y - exact)) < 1e-9 * np.max(np.abs(exact))
    z = [complex(mp.exp(q * T)) for q in poles]
    got = [complex(*e["z"]) for e in json.loads(cli("modes", d, "--json"))["eigenvalues"]]
    assert len(got) == order
    for w in z:
        assert min(abs(g - w) for g in got) < 1e-9, (w, got)
    f = [fc / 4, fc, min(4 * fc, 0.45 * rate)]
    for fi in f:
        table = cli("tf", d, "--in", "h.in", "--out", "h.out", "--fmin", fi, "--fmax", fi * 1.000001,
                    "--points", 2, "-o", "-").split()[1]
        cells = [float(v) for v in table.split(",")]
        zk = mp.exp(2j * mp.pi * mp.mpf(cells[0]) * T)
        h = complex(mp.fsum(r * (mp.exp(q * T) - 1) / q / (zk - mp.exp(q * T))
                            for r, q in zip(residues, poles)))
        assert abs(complex(cells[3], cells[4]) - h) < 1e-9 * abs(h), (fi, cells, h)


def test_non_normal_state_spaces_are_the_exact_hold(tmp_path):
    rng = np.random.default_rng(7)
    refused = []
    for cond in [1e2, 1e3, 1e4, 1e6, 1e8, 1e12]:
        # A = V·Λ·V⁻¹ with V of condition `cond`: stable, far from normal.
        u, _, vt = np.linalg.svd(rng.standard_normal((4, 4)))
        v = u @ np.diag(np.logspace(0, -np.log10(cond), 4)) @ vt
        lam = -np.array([3.0, 40.0, 700.0, 9000.0])
        a = v @ np.diag(lam) @ np.linalg.inv(v)
        b = rng.standard_normal((4, 1))
        c = rng.standard_normal((1, 4))
        rows = lambda m: "; ".join(" ".join(num(x) for x in r) for r in m)
        d = tmp_path / "ss.xml"
        d.write_text(f"""<diagram name="ss" rate="1024" duration="1">
  <block name="one" type="Constant"><param name="value" value="1"/></block>
  <block name="s" type="StateSpace"><param name="A" value="{rows(a)}"/>
    <param name="B" value="{rows(b)}"/><param name="C" value="{rows(c)}"/>
    <param name="D" value="0"/></block>
  <connect from="one.out" to="s.in1"/><probe name="y" signal="s.out1"/></diagram>""")
        r = subprocess.run([EXE, "run", d, "--duration", "0.05", "-o", tmp_path / "y.csv",
                            "--quiet"], capture_output=True, text=True)
        if r.returncode:  # refused, saying why — never a wrong answer
            assert r.returncode == 2 and "cannot be computed to 1e-11" in r.stderr, r.stderr
            assert "ss.xml:3: error: block 's' (StateSpace)" in r.stderr, r.stderr
            refused.append(cond)
            continue
        y = np.loadtxt(tmp_path / "y.csv", delimiter=",", skiprows=1)[:, 1]
        A = mp.matrix([[mp.mpf(float(num(x))) for x in r] for r in a])
        B = mp.matrix([[mp.mpf(float(num(x)))] for x in b[:, 0]])
        C = mp.matrix([[mp.mpf(float(num(x))) for x in c[0]]])
        aug = mp.zeros(5, 5)
        for i in range(4):
            for j in range(4):
                aug[i, j] = A[i, j] / 1024
            aug[i, 4] = B[i, 0] / 1024
        e = mp.expm(aug)
        ad, bd = e[0:4, 0:4], e[0:4, 4]
        x = mp.zeros(4, 1)
        exact = []
        for _ in range(len(y)):
            exact.append(float((C * x)[0, 0]))
            x = ad * x + bd
        exact = np.array(exact)
        assert np.max(np.abs(y - exact)) < 1e-9 * np.max(np.abs(exact)), cond
    assert 1e2 not in refused and 1e3 not in refused, refused  # mildly non-normal: held


def test_a_pole_far_beyond_the_rate_is_held_exactly_or_refused(tmp_path):
    # H = 1/(1e-300·s + 1): a pole at −1e300 rad/s, a 1 ms step, Ad = 0 and
    # Bd = 1e-300 against C = 1e300. Held, it is y = 1 from the first step
    # on (it once ran as 0 forever); where the hold cannot be checked to
    # 1e-11 (double precision underflows on the way) it is refused, naming
    # the block — never a wrong answer.
    d = tmp_path / "fast.xml"
    d.write_text("""<diagram name="f" rate="1000" duration="0.01">
  <block name="one" type="Constant"><param name="value" value="1"/></block>
  <block name="h" type="TransferFunction"><param name="den" value="1e-300 1"/></block>
  <connect from="one.out" to="h.in"/><probe name="y" signal="h.out"/></diagram>""")
    r = subprocess.run([EXE, "run", d, "-o", "-", "--quiet"], capture_output=True, text=True)
    if r.returncode:
        assert r.returncode == 2 and r.stdout == ""
        assert "fast.xml:3: error: block 'h' (TransferFunction)" in r.stderr, r.stderr
        assert "cannot be computed to 1e-11" in r.stderr
        return
    y = [float(row.split(",")[1]) for row in r.stdout.split()[1:]]
    assert y[0] == 0 and all(abs(v - 1) < 1e-15 for v in y[1:]), y
