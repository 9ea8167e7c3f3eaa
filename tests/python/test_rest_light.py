"""run --start rest with light: a suspended end mirror pushed by its
cavity's light comes to rest where its pendulum balances the push, x =
F_end·C (C its compliance, from `tf` at DC), and stays there. (Judged at
rest against the largest state, the light's fields, this diagram was once
left as it started, the output bit for bit a plain run's, exit 0.)"""

import csv
import os
import subprocess

import numpy as np

EXE = os.environ.get("E2ESIM_EXE", "e2esim")

MIRROR = '<block name="m" type="RigidBody"><param name="preset" value="SOS"/></block>'
PUSHED = f"""<diagram name="push" rate="16384" duration="0.5">
  {MIRROR}
  <block name="arm" type="FabryPerot">
    <param name="length" value="4000"/><param name="power" value="1e-4"/>
    <param name="T_in" value="0.014"/><param name="T_end" value="5e-6"/>
  </block>
  <connect from="m.x" to="arm.x_end"/>
  <connect from="arm.F_end" to="m.F_x"/>
  <probe name="x" signal="m.x"/><probe name="F" signal="arm.F_end"/>
</diagram>
"""


def cli(*args):
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def columns(path):
    rows = list(csv.reader(open(path)))
    return {n: np.array([float(r[j]) for r in rows[1:]]) for j, n in enumerate(rows[0])}


def test_a_mirror_pushed_by_light_starts_where_its_pendulum_balances_the_push(tmp_path):
    d = tmp_path / "push.xml"
    d.write_text(PUSHED)
    cli("run", d, "-o", tmp_path / "plain.csv", "--quiet")
    cli("run", d, "--start", "rest", "-o", tmp_path / "rest.csv", "--quiet")
    plain, rest = columns(tmp_path / "plain.csv"), columns(tmp_path / "rest.csv")
    assert plain["x"][0] == 0 and plain["x"][-1] != 0  # from 0 the push moves it
    # The compliance x/F_x at DC, from tf far below the pendulum (1 Hz).
    alone = tmp_path / "alone.xml"
    alone.write_text(f'<diagram rate="16384" duration="1">{MIRROR}</diagram>')
    tf = [r.split(",") for r in cli("tf", alone, "--in", "m.F_x", "--out", "m.x", "--fmin",
                                    "1e-4", "--fmax", "2e-4", "-o", "-").split()[1:]]
    compliance = float(tf[0][3])  # re; (f/f0)² ~ 1e-8 from DC
    x, f = rest["x"], rest["F"]
    assert x[0] > 1e-11
    assert abs(x[0] - f[0] * compliance) < 1e-6 * x[0], (x[0], f[0] * compliance)
    # And it stays there: nothing else acts on it.
    assert np.max(np.abs(x - x[0])) <= 1e-12 * x[0]
