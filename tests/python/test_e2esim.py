"""The Python module against the command line, bit for bit, and the
co-simulation interface. Run by ctest (tests/CMakeLists.txt) with
E2ESIM_EXE, E2ESIM_SOURCE_DIR and PYTHONPATH set."""

import csv
import io
import json
import os
import re
import subprocess

import numpy as np
import pytest

import e2esim

EXE = os.environ.get("E2ESIM_EXE", "e2esim")
SRC = os.environ.get("E2ESIM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
MIRROR = os.path.join(SRC, "examples", "mirror_sos.xml")
DRIVEN = os.path.join(SRC, "examples", "driven_sos.xml")


def cli(*args):
    r = subprocess.run([EXE, *args], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def read_csv(text):
    rows = list(csv.reader(io.StringIO(text)))
    head, body = rows[0], rows[1:]
    return {name: [r[j] for r in body] for j, name in enumerate(head)}


def column(values):
    return np.array([float(v) for v in values if v != ""])


def test_run_is_the_command_lines_run_bit_for_bit():
    m = e2esim.load(DRIVEN, duration=0.5)
    r = m.run(probes=["sus.sus.mirror.x_dot", "sus.sus.control.G1.out"])
    table = read_csv(cli("run", DRIVEN, "--duration", "0.5", "--quiet",
                         "--probe", "sus.sus.mirror.x_dot", "--probe", "sus.sus.control.G1.out"))
    assert r.names == list(table)[1:]
    for name in r.names:
        assert np.array_equal(r[name], column(table[name])), name
    assert r.units["x"] == "m"
    assert r.channels["sus.sus.mirror.x_dot"] == "sus.sus.mirror.x_dot"
    assert np.array_equal(r.t, column(table["t"])[: len(r.t)]) or r.every[r.names[0]] != 1
    t = r.times(r.names[0])
    assert t[1] - t[0] == r.every[r.names[0]] / r.rate
    # only=True: the diagram's probes left out
    assert e2esim.load(MIRROR, duration=0.01).run(probes=["mirror.x"], only=True).names == [
        "mirror.x"]


def test_modes_are_the_command_lines_bit_for_bit():
    got = e2esim.load(MIRROR).modes()
    want = json.loads(cli("modes", "--json", MIRROR))
    assert len(got["modes"]) == len(want["modes"]) == 3
    for g, w in zip(got["modes"], want["modes"]):
        assert (g["f_hz"], g["q"], g["gamma"], g["stability"]) == (
            w["f_hz"], w["q"], w["gamma"], w["stability"])
        for name, (re, im) in w["vector"].items():
            assert g["vector"][name] == complex(re, im)
    assert got["stability"] == want["stability"] == "stable"


def test_an_undamped_modes_q_is_inf(tmp_path):
    """modes --json writes q as a number or "inf" (never null); Python's is
    float("inf")."""
    d = tmp_path / "free.xml"
    d.write_text('<diagram name="free" rate="16384"><block name="mirror" type="RigidBody">'
                 '<param name="preset" value="SOS"/></block></diagram>')
    want = json.loads(cli("modes", "--json", str(d)))
    assert len(want["modes"]) == 3
    assert [w["q"] for w in want["modes"]] == ["inf"] * 3
    got = e2esim.load(str(d)).modes()
    assert [g["q"] for g in got["modes"]] == [float("inf")] * 3
    z = [complex(*e["z"]) for e in want["eigenvalues"]]
    assert np.array_equal(got["z"], np.array(z))


def test_tf_is_the_command_lines_bit_for_bit():
    table = read_csv(cli("tf", MIRROR, "--in", "mirror.F_x", "--out", "mirror.x",
                         "--fmin", "0.1", "--fmax", "30", "--points", "50"))
    f = column(table["f"])
    h = e2esim.load(MIRROR).tf("mirror.F_x", "mirror.x", f)
    assert np.array_equal(h.real, column(table["re"]))
    assert np.array_equal(h.imag, column(table["im"]))
    # and the state space gives the same response, to rounding
    ss = e2esim.load(MIRROR).linearize(["mirror.F_x"], ["mirror.x"])
    assert np.allclose(ss.response(f)[:, 0, 0], h, rtol=1e-6)


def test_loop_is_the_command_lines_bit_for_bit():
    damped = os.path.join(SRC, "examples", "damped_los.xml")
    want = json.loads(cli("loop", damped, "--open", "sus.sus.control.G3.in", "--fmax", "100",
                          "--json"))
    m = e2esim.load(damped)
    got = m.loop("sus.sus.control.G3.in", [0.5, 1.0], fmax=100)
    assert got["driver"] == want["driver"] == "sus.sus.input.U4.out3"
    assert len(got["unity_gain"]) == len(want["unity_gain"]) == 2
    for g, w in zip(got["unity_gain"] + got["phase_crossover"],
                    want["unity_gain"] + want["phase_crossover"]):
        assert g == w
    assert got["closed_loop"] == want["closed_loop"] == "stable"
    # The gain's sign flipped: negative damping, negative margins, unstable.
    flipped = e2esim.load(damped, set={"sus.g_yaw": "-2*2*pi*0.50"})
    bad = flipped.loop("sus.sus.control.G3.in", [1.0], fmax=100)
    assert bad["closed_loop"] == "unstable"
    assert [round(c["phase_margin_deg"], 4) for c in bad["unity_gain"]] == [-89.2077, -94.6152]
    # With the loop closed, an excitation added at the cut reaches what drove
    # it as h = -T = -L/(1 + L): so L = -h/(1 + h).
    h = m.tf("sus.sus.control.G3.in", "sus.sus.input.U4.out3", [0.5, 1.0])
    assert np.allclose(got["L"], -h / (1 + h), rtol=1e-9, atol=0)
    with pytest.raises(e2esim.Error, match="nothing drives"):
        m.loop("sus.sus.mirror.x_sp", [1.0])
    # points as the command line's --points: a whole number from 2 to 10^6
    # (2.5 was once taken as 2).
    for bad in [2.5, 1, 10**7, "20", True]:
        with pytest.raises(e2esim.Error, match="points: .*a whole number of frequencies from 2 "
                                               "to 1000000"):
            m.loop("sus.sus.control.G3.in", [1.0], fmax=100, points=bad)
    assert m.loop("sus.sus.control.G3.in", [1.0], fmax=100, points=2000.0)["unity_gain"] == \
        got["unity_gain"]


def test_a_run_longer_than_memory_names_the_duration():
    # Once MemoryError: std::bad_alloc.
    with pytest.raises(e2esim.Error, match=r"duration: 1e\+13 s at .* more than this "
                                           r"machine's memory"):
        e2esim.load(MIRROR).run(duration=1e13)


def test_budget_is_the_command_lines_bit_for_bit():
    seismic = os.path.join(SRC, "examples", "seismic_sos.xml")
    table = read_csv(cli("budget", seismic, "--out", "sus.x", "--points", "20"))
    got = e2esim.load(seismic).budget("sus.x", column(table["f"]))
    assert list(got["terms"]) == ["ground.out"]
    assert np.array_equal(got["terms"]["ground.out"], column(table["ground.out"]))
    assert np.array_equal(got["total"], column(table["total"]))


def test_linearize_is_the_command_lines_bit_for_bit(tmp_path):
    want = json.loads(cli("linearize", MIRROR, "--in", "mirror.F_x", "--in", "mirror.tau_pitch",
                          "--out", "mirror.x", "--out", "mirror.pitch"))
    got = e2esim.load(MIRROR).linearize(["mirror.F_x", "mirror.tau_pitch"],
                                        ["mirror.x", "mirror.pitch"])
    for k in "ABCD":
        assert np.array_equal(getattr(got, k), np.array(want[k], dtype=float)), k
    assert got.dt == want["dt"] and got.states == want["states"]
    assert got.inputs == want["inputs"] and got.outputs == want["outputs"]
    h5py = pytest.importorskip("h5py")
    cli("linearize", MIRROR, "--in", "mirror.F_x", "--out", "mirror.x", "-o",
        str(tmp_path / "ss.h5"))
    with h5py.File(tmp_path / "ss.h5") as f:
        assert np.array_equal(f["A"][()], got.A)
        assert f.attrs["dt"] == got.dt
        assert [s.decode() if isinstance(s, bytes) else s for s in f["states"][()]] == got.states


def test_hdf5_output_is_the_csv_bit_for_bit_with_gwpys_attributes(tmp_path):
    h5py = pytest.importorskip("h5py")
    args = [DRIVEN, "--duration", "0.3", "--quiet", "--probe", "sus.sus.mirror.*_dot"]
    table = read_csv(cli("run", *args))
    cli("run", *args, "-o", str(tmp_path / "o.h5"))
    with h5py.File(tmp_path / "o.h5") as f:
        assert f.attrs["status"] == "complete"
        assert f.attrs["diagram"] == DRIVEN and f.attrs["seed"] == 0
        for name in list(table)[1:]:
            d = f[name]
            assert np.array_equal(d[()], column(table[name])), name
            # gwpy builds a TimeSeries from exactly these attributes
            assert set(d.attrs) == {"name", "channel", "unit", "x0", "epoch", "dx"}
            assert d.attrs["name"] == name and d.attrs["x0"] == 0
            assert d.chunks is not None and d.compression == "gzip"


def test_a_python_loop_around_a_diagram_is_the_diagrams_own_loop(tmp_path):
    # A spring closed in Python, one step late: F_x[k+1] = -g·x[k] — the
    # same as a diagram with Gain → Delay; bit for bit.
    g = 30.0
    loop = tmp_path / "loop.xml"
    loop.write_text(f"""<diagram name="loop" rate="16384" duration="0.05">
  <block name="mirror" type="RigidBody"><param name="preset" value="SOS"/></block>
  <block name="g" type="Gain"><param name="k" value="{-g}"/></block>
  <block name="z" type="Delay"/>
  <block name="kick" type="Step"><param name="after" value="1e-3"/></block>
  <connect from="kick.out" to="mirror.x_sp"/>
  <connect from="mirror.x" to="g.in"/><connect from="g.out" to="z.in"/>
  <connect from="z.out" to="mirror.F_x"/>
  <probe name="x" signal="mirror.x"/>
</diagram>""")
    want = e2esim.load(str(loop)).run()["x"]
    open_loop = tmp_path / "open.xml"
    open_loop.write_text("""<diagram name="open" rate="16384" duration="0.05">
  <block name="mirror" type="RigidBody"><param name="preset" value="SOS"/></block>
  <block name="kick" type="Step"><param name="after" value="1e-3"/></block>
  <connect from="kick.out" to="mirror.x_sp"/>
</diagram>""")
    sim = e2esim.load(str(open_loop)).simulator()
    assert "mirror.F_x" in sim.free_inputs
    x = []
    for k in range(len(want)):
        sim.step()
        x.append(sim.output("mirror.x"))
        sim.set_input("mirror.F_x", -g * sim.output("mirror.x"))
    assert np.array_equal(np.array(x), want)
    # state() and set_state(): a saved state replays the same steps
    sim.reset()
    sim.step(10)
    saved = sim.state()
    sim.step(5)
    after = sim.output("mirror.x")
    sim.set_state(saved)
    sim.step(5)
    assert sim.output("mirror.x") == after
    assert len(sim.state_names) == len(saved)
    # an array is consumed one sample per step, and running out is an error
    sim.reset()
    sim.set_input("mirror.F_x", np.ones(3))
    sim.step(3)
    with pytest.raises(e2esim.RunError, match="run out"):
        sim.step()


def test_the_simulator_applies_the_diagrams_events_as_run_does(tmp_path):
    d = tmp_path / "events.xml"
    d.write_text("""<diagram name="e" rate="1000" duration="0.03">
  <param name="gain" value="1"/>
  <block name="c" type="Constant"><param name="value" value="1"/></block>
  <block name="g" type="Gain"><param name="k" value="gain"/></block>
  <block name="i" type="Integrator"/>
  <connect from="c.out" to="g.in"/><connect from="g.out" to="i.in"/>
  <event time="0.0105" set="gain=3"/>
  <event time="0.02" set="c.value=-1"/>
  <probe name="y" signal="g.out"/><probe name="x" signal="i.out"/>
</diagram>""")
    want = e2esim.load(str(d)).run()
    assert want["y"][10] == 1 and want["y"][11] == 3 and want["y"][20] == -3
    sim = e2esim.load(str(d)).simulator()
    for _ in range(2):  # and again after reset(): the diagram's own values
        y, x = [], []
        for k in range(len(want["y"])):
            sim.step()
            y.append(sim.output("g.out"))
            x.append(sim.output("i.out"))
        assert np.array_equal(np.array(y), want["y"])
        assert np.array_equal(np.array(x), want["x"])
        sim.reset()


def test_errors_carry_file_line_and_message(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text('<diagram name="b" rate="100" duration="1">\n'
                   '  <block name="g" type="Gain"><param name="k" value="2"/></block>\n'
                   '  <block name="h" type="Gian"/>\n</diagram>\n')
    with pytest.raises(e2esim.Error) as e:
        e2esim.load(str(bad))
    assert e.value.file == str(bad) and e.value.line == 3
    assert "unknown block type 'Gian'" in e.value.message and "did you mean 'Gain'" in e.value.message
    m = e2esim.load(MIRROR)
    with pytest.raises(e2esim.Error, match="did you mean 'mirror.x'"):
        m.run(duration=0.01, probes=["mirror.xx"])
    with pytest.raises(e2esim.Error, match="is an output"):
        m.tf("mirror.x", "mirror.x", [1.0])
    with pytest.raises(e2esim.Error, match="driven by the diagram"):
        e2esim.load(DRIVEN).simulator().set_input("sus.sus.mirror.F_x", 1.0)
    with pytest.raises(e2esim.Error, match="--set|no parameter"):
        e2esim.load(MIRROR, set={"nothing": 1})


@pytest.mark.parametrize("call, says", [
    (lambda: e2esim.load(MIRROR, seed=-1), "seed: must be a whole number from 0 to 2^64 - 1"),
    (lambda: e2esim.load(MIRROR, seed=2**64), "seed: must be a whole number"),
    (lambda: e2esim.load(MIRROR, duration="long"), "duration: give a positive number of seconds"),
    (lambda: e2esim.load(MIRROR, rate=-5), "rate: must be a positive rate in Hz"),
    (lambda: e2esim.load(MIRROR, set=["a=1"]), "set: give a dict"),
    (lambda: e2esim.load(MIRROR, duration=0.01).run(probes="nothing.out"), "nothing.out"),
    (lambda: e2esim.load(MIRROR).run(probes=5), "probes: give a name or a list of names"),
    (lambda: e2esim.load(MIRROR).run(threads="2"), "threads: give a whole number"),
    (lambda: e2esim.load(MIRROR).linearize(inputs="nothing.in"), "nothing.in"),
    (lambda: e2esim.load(MIRROR).tf("mirror.x_sp", "mirror.x", np.ones((2, 2))),
     "f: give a number or a 1-D array of frequencies, not an array of shape (2, 2)"),
    (lambda: e2esim.load(MIRROR).tf(3, "mirror.x", 1.0), "input: give a name"),
    (lambda: e2esim.sweep(MIRROR, seeds=1e12), "seeds: must be a whole number from 1 to 10000000"),
    (lambda: e2esim.sweep(MIRROR, seeds="3"), "seeds: give a whole number"),
])
def test_argument_mistakes_are_errors_naming_the_argument(call, says):
    with pytest.raises(e2esim.Error, match=re.escape(says)):
        call()


def test_simulator_argument_mistakes_are_errors_naming_the_argument():
    sim = e2esim.load(MIRROR).simulator()
    n = len(sim.state_names)
    name = sim.free_inputs[0]
    for value in ["x", None, [[1.0, 2.0]], ["a", "b"]]:
        with pytest.raises(e2esim.Error, match="set_input: .*give a number or a 1-D array"):
            sim.set_input(name, value)
    for steps in [2**63, -1, 1.5, True, "3"]:
        with pytest.raises(e2esim.Error, match="step: n must be a whole number"):
            sim.step(steps)
    with pytest.raises(e2esim.Error, match=r"set_state: .*not an array of shape \(%d, 1\)" % n):
        sim.set_state(np.zeros((n, 1)))
    with pytest.raises(e2esim.Error, match="set_state: give a 1-D array"):
        sim.set_state(["a"] * n)
    sim.step(np.int64(2))  # numpy integers are whole numbers
    sim.set_input(name, np.float32(1e-9))
    assert sim.step_index == 2


def test_timeseries_needs_gwpy():
    r = e2esim.load(MIRROR, duration=0.01).run()
    try:
        import gwpy  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="gwpy"):
            r.timeseries("x")
    else:
        ts = r.timeseries("x")
        assert ts.dt.value == r.every["x"] / r.rate


def test_the_worked_example_of_docs_python_md(tmp_path):
    script = os.path.join(SRC, "examples", "python", "loop_margin.py")
    r = subprocess.run(["/usr/bin/python3", script, str(tmp_path)], capture_output=True, text=True,
                       env={**os.environ, "MPLBACKEND": "Agg"})
    assert r.returncode == 0, r.stderr
    words = r.stdout.split()
    ugf = float(words[words.index("frequency") + 1])
    margin = float(words[words.index("margin") + 1])
    # Checked against the engine's own tf: |L| = 1 and the phase there.
    m = e2esim.load(os.path.join(SRC, "examples", "open_loop_damping.xml"))
    L = m.tf("mirror.F_x", "damp.out", [ugf])[0]
    assert abs(abs(L) - 1) < 1e-3
    assert abs(margin - (180 + np.degrees(np.angle(L)))) < 0.05
    # Velocity damping well above the 1 Hz modes: 90° less the lag of the
    # two 30 Hz poles, 2·atan(f/30).
    assert abs(margin - (90 - 2 * np.degrees(np.arctan(ugf / 30)))) < 1.0
    assert (tmp_path / "loop_margin_run.png").stat().st_size > 1000


SEISMIC = os.path.join(SRC, "examples", "seismic_sos.xml")


@pytest.mark.parametrize("reduce", ["none", "rms", "asd"])
def test_sweep_is_the_command_lines_sweep_bit_for_bit(tmp_path, reduce):
    import h5py

    out = tmp_path / "s.h5"
    cli("sweep", SEISMIC, "--duration", "4", "--set", "sus.g_x=0:2:2", "--set",
        "sus.g_pitch=1,3", "--seeds", "2", "--seed", "5", "--reduce", reduce, "--segment", "256",
        "--quiet", "-j", "2", "-o", str(out))
    r = e2esim.sweep(SEISMIC, set={"sus.g_x": "0:2:2", "sus.g_pitch": [1, 3]}, seeds=2, seed=5,
                     duration=4, reduce=reduce, segment=256, threads=1)
    assert len(r.members["seed"]) == 8 and r.failed == []
    with h5py.File(out) as f:
        assert list(r.members["seed"]) == list(f["members/seed"][:])
        assert list(r.members["setting"]) == list(f["members/setting"][:])
        assert [float(v) for v in r.settings["sus.g_pitch"]] == list(f["settings/sus.g_pitch"][:])
        for p in r.probes:
            if reduce == "none":
                for m in range(8):
                    assert np.array_equal(r.runs[m][p], f[f"runs/{m:06d}/{p}"][:])
            elif reduce == "rms":
                assert np.array_equal(r.rms[p], f[f"rms/{p}"][:])
            else:
                assert np.array_equal(r.f, f[f"asd/{p}/f"][:])
                assert np.array_equal(r.f_of[p], f[f"asd/{p}/f"][:])
                for name in ["median", "p05", "p95"]:
                    assert np.array_equal(getattr(r, name)[p], f[f"asd/{p}/{name}"][:])
                assert np.array_equal(r.asd[p], f[f"asd/{p}/members"][:])


def test_probes_at_other_intervals_have_their_own_frequencies(tmp_path):
    d = tmp_path / "two.xml"
    d.write_text("""<diagram name="t" rate="256" duration="8">
  <block name="g" type="WhiteNoise"/>
  <probe name="a" signal="g.out"/><probe name="b" signal="g.out" every="4"/>
</diagram>""")
    r = e2esim.sweep(str(d), seeds=2, reduce="asd", segment=64)
    assert r.f is None  # no one grid is right for both
    assert r.f_of["a"][-1] == 128.0 and r.f_of["b"][-1] == 32.0
    assert len(r.f_of["a"]) == len(r.f_of["b"]) == 33
    assert r.asd["b"].shape == (2, 33)


def test_sweep_sizes_past_the_limits_are_errors_naming_the_argument():
    with pytest.raises(e2esim.Error, match="seeds: must be a whole number from 1 to 10000000"):
        e2esim.sweep(SEISMIC, seeds=10**12)
    with pytest.raises(e2esim.Error, match="seed: .*pass 2\\^64"):
        e2esim.sweep(SEISMIC, seeds=2, seed=2**64 - 1)


def test_sweep_member_is_the_run_with_its_seed_and_setting():
    r = e2esim.sweep(SEISMIC, set={"sus.g_x": [0.5, 2.0]}, seeds=2, seed=3, duration=2)
    run = e2esim.load(SEISMIC, set={"sus.g_x": "2.0"}, duration=2, seed=4).run()
    for p in r.probes:
        assert np.array_equal(r.runs[3][p], run[p])


def test_sweep_records_a_failing_member_and_raises_for_a_bad_definition():
    r = e2esim.sweep(SEISMIC, set={"sus.g_x": [1, -1e9]}, duration=1, reduce="rms")
    assert r.failed == [1] and "infinite" in r.members["message"][1]
    assert np.isnan(r.rms["x"][1]) and r.rms["x"][0] > 0
    with pytest.raises(e2esim.Error):
        e2esim.sweep(SEISMIC, set={"sus.g_x": "1:2"}, duration=1)
    with pytest.raises(e2esim.Error):
        e2esim.sweep(SEISMIC, set={"sus.nothing": [1]}, duration=1)


def test_batches_and_threads_give_the_scalar_runs_numbers(tmp_path):
    # Twelve identical suspension boxes (other gains): one batch of lanes.
    blocks = "".join(
        f'<block name="s{i}" type="SuspendedMirror"><param name="pitch0" value="1e-6"/>'
        f'<param name="g_x" value="{8 + i}"/><param name="g_pitch" value="9"/></block>'
        f'<block name="n{i}" type="WhiteNoise"><param name="sigma" value="1e-9"/>'
        f'<param name="seed" value="{i}"/></block><connect from="n{i}.out" to="s{i}.x_sp"/>'
        for i in range(12))
    path = tmp_path / "many.xml"
    path.write_text('<diagram name="many" rate="16384" duration="0.1">'
                    '<include file="suspension.xml"/>' + blocks +
                    '<probe signal="s0.mirror.x"/><probe signal="s11.mirror.pitch_dot"/></diagram>')
    m = e2esim.load(str(path))
    off = m.run(batch="off")
    table = read_csv(cli("run", str(path), "--quiet", "--threads", "2"))
    for r in (m.run(), m.run(threads=2)):
        for name in off.names:
            assert np.array_equal(r[name], off[name]), name
            assert np.array_equal(r[name], column(table[name])), name
    fast = m.run(batch="fast")
    for name in off.names:
        assert np.allclose(fast[name], off[name], rtol=0, atol=1e-12 * np.abs(off[name]).max())
    with pytest.raises(ValueError, match="batch must be"):
        m.run(batch="quick")
    with pytest.raises(ValueError, match="threads"):
        m.run(threads=0)


LONG = """<diagram name="w" rate="16384" duration="3000">
  <block name="n" type="WhiteNoise"/>
  <probe name="a" signal="n.out"/>
</diagram>"""


@pytest.mark.parametrize(
    "call",
    [
        "e2esim.sweep(PATH, seeds=4, threads=2, reduce='rms')",
        "e2esim.load(PATH).run()",
        "e2esim.load(PATH).simulator().step(10**10)",
    ],
)
def test_ctrl_c_raises_keyboard_interrupt_within_seconds(tmp_path, call):
    # Ctrl-C during a long run, step() or sweep is Python's KeyboardInterrupt,
    # at once: the engine runs Python's signal handlers as it goes.
    path = tmp_path / "long.xml"
    path.write_text(LONG)
    script = (
        "import sys, e2esim\n"
        f"PATH = {str(path)!r}\n"
        "print('started', flush=True)\n"
        "try:\n"
        f"    {call}\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted')\n"
    )
    import sys
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    first = p.stdout.readline().strip()
    if first != "started":
        p.kill()
        _, err = p.communicate()
        pytest.fail(f"the script did not start: {err}")
    import signal
    import time

    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    try:
        out, _ = p.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        pytest.fail("still running 10 s after SIGINT")
    assert out.strip() == "interrupted"


def test_a_probe_is_named_as_drawn_when_fusion_removes_its_block(tmp_path):
    # A unit matrix after a filter becomes a wire when linear chains are
    # fused: its probe still records, and is named and unit-labelled as,
    # the matrix's output (it was named the filter's, in `run`'s HDF5 file
    # too, and sweeps refused a setting for "changing the probes").
    path = tmp_path / "unit.xml"
    path.write_text("""<diagram name="u" rate="64" duration="1">
  <block name="g" type="WhiteNoise"/>
  <block name="f" type="Filter"><param name="design" value="zpk([],[3],1,&quot;n&quot;)"/></block>
  <block name="m" type="Matrix"><param name="rows" value="1;1"/></block>
  <connect from="g.out" to="f.in"/><connect from="f.out" to="m.in1"/>
  <probe signal="m.out*"/>
</diagram>""")
    r = e2esim.load(path).run()
    assert r.channels == {"m.out1": "m.out1", "m.out2": "m.out2"}
    out = tmp_path / "u.h5"
    cli("run", str(path), "-o", str(out))
    import h5py
    with h5py.File(out) as f:
        assert f["m.out1"].attrs["channel"] == "m.out1"
    s = e2esim.sweep(str(path), set={"m.rows": ["1;1", "2;2"]}, reduce="rms")
    assert list(s.members["status"]) == ["ok", "ok"] or list(s.members["status"]) == [1, 1]


def test_a_set_value_of_the_wrong_kind_is_an_error_naming_it(tmp_path):
    with pytest.raises(e2esim.Error, match=r"set\['k'\]"):
        e2esim.sweep(DRIVEN, set={"k": object()})
    with pytest.raises(e2esim.Error, match="set: the names must be strings"):
        e2esim.sweep(DRIVEN, set={3: [1, 2]})


def test_free_inputs_are_those_nothing_drives():
    """A quadruple suspension is one continuous group: the inputs its stages
    drive inside it (each lower stage's load on the one above, each stage's
    suspension point from the one above) are coupled, not free; free_inputs
    lists only inputs nothing drives, and set_input on a coupled one is an
    error rather than an addition to the coupling."""
    sim = e2esim.load(os.path.join(SRC, "examples", "quad_seismic.xml")).simulator()
    free = sim.free_inputs
    # The top's pitch and yaw points (the ground drives x), each stage's
    # forces and torques, and the test mass's load ports (nothing hangs below).
    want = ["sus.sus.top.body.yaw_sp", "sus.sus.top.body.pitch_sp"]
    for stage in ("uim", "pum", "tm"):
        want += [f"sus.sus.{stage}.body.{p}" for p in ("F_x", "tau_pitch", "tau_yaw")]
    want += [f"sus.sus.tm.body.{p}" for p in ("F_load", "tau_yaw_load", "tau_pitch_load")]
    assert sorted(free) == sorted(want), free
    inner = "sus.sus.uim.body.x_sp"
    assert inner not in free
    with pytest.raises(e2esim.Error, match="driven by the diagram"):
        sim.set_input(inner, 1e-9)


def test_a_warning_about_a_setting_names_it_in_each_front_ends_words(tmp_path):
    # The engine's warnings are structured (where, what): the command line
    # words a setting as its option, Python as its argument; a warning in a
    # file keeps the file's line.
    d = tmp_path / "f.xml"
    d.write_text('<diagram name="f" rate="1024" duration="0.01">\n'
                 '  <block name="f" type="Filter"><param name="design" value="gain(1)"/></block>\n'
                 '  <block name="c" type="Constant"/><connect from="c.out" to="f.in"/>\n'
                 '</diagram>\n')
    design = 'zpk([],[.1],1,"n")'
    m = e2esim.load(str(d), set={"f.design": design})
    assert len(m.warnings) == 1, m.warnings
    said = "a root written '.1' is read as 1"
    assert m.warnings[0].startswith(f"set['f.design']: warning: in design '{design}': {said}"), \
        m.warnings
    r = subprocess.run([EXE, "check", str(d), "--set", "f.design=" + design],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert f"e2esim: warning: --set f.design: in design '{design}': {said}" in r.stderr, r.stderr
    d.write_text(d.read_text().replace("gain(1)", design.replace('"', "&quot;")))
    assert e2esim.load(str(d)).warnings[0].startswith(f"{d}:2: warning: in design '{design}': {said}")
