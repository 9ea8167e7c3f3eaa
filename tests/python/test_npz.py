"""run -o NAME.npz: a NumPy archive — the array t (the CSV's rows' times)
and one array per probe (the CSV's column without its empty fields) —
equal to the run's CSV bit for bit, as numpy.load reads it; also with
probes of different intervals, and for a run stopped with --keep-partial.
A sweep into a folder writes each member's run with the same sinks
(`--format npz` or csv), each equal to `run --seed` of that member; a
sweep refuses NAME.npz rather than make a folder of it."""

import csv
import os
import signal
import subprocess
import time
import zipfile

import numpy as np

EXE = os.environ.get("E2ESIM_EXE", "e2esim")
SOURCE = os.environ.get("E2ESIM_SOURCE_DIR", ".")


def run(*args):
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


def csv_columns(path):
    rows = [r for r in csv.reader(open(path)) if r and not r[0].startswith("#")]
    return {n: np.array([float(r[j]) for r in rows[1:] if j < len(r) and r[j] != ""])
            for j, n in enumerate(rows[0])}


def assert_equal_to_csv(npz, csv_path):
    with zipfile.ZipFile(npz) as z:
        assert z.testzip() is None  # every member's CRC
    z = np.load(npz)
    cols = csv_columns(csv_path)
    assert list(z.files) == list(cols), (z.files, list(cols))
    for name, col in cols.items():
        a = z[name]
        assert a.dtype == np.float64 and a.ndim == 1
        assert np.array_equal(a.view(np.uint64), col.view(np.uint64)), name  # bit for bit


def test_an_archive_is_the_csv_bit_for_bit(tmp_path):
    d = os.path.join(SOURCE, "examples", "damped_los.xml")
    run("run", d, "-o", tmp_path / "r.npz", "--quiet")
    run("run", d, "-o", tmp_path / "r.csv", "--quiet")
    assert_equal_to_csv(tmp_path / "r.npz", tmp_path / "r.csv")


def test_probes_of_different_intervals(tmp_path):
    d = tmp_path / "mixed.xml"
    d.write_text("""<diagram name="mixed" rate="1000" duration="1.3">
  <block name="s" type="Sine"><param name="frequency" value="3"/></block>
  <block name="n" type="WhiteNoise"><param name="sigma" value="1"/></block>
  <probe name="every" signal="s.out"/>
  <probe name="third" signal="n.out" every="3"/>
  <probe name="seventh" signal="s.out" every="7"/>
</diagram>""")
    run("run", d, "-o", tmp_path / "m.npz", "--quiet")
    run("run", d, "-o", tmp_path / "m.csv", "--quiet")
    assert_equal_to_csv(tmp_path / "m.npz", tmp_path / "m.csv")
    z = np.load(tmp_path / "m.npz")
    assert len(z["t"]) == 1300 and len(z["third"]) == 434 and len(z["seventh"]) == 186


def test_a_stopped_run_keeps_a_whole_archive(tmp_path):
    d = os.path.join(SOURCE, "examples", "seismic_sos.xml")
    out = tmp_path / "long.npz"
    p = subprocess.Popen([EXE, "run", d, "--duration", "1e5", "--keep-partial", "-o", out,
                          "--quiet"], stderr=subprocess.PIPE, text=True)
    time.sleep(2)
    p.send_signal(signal.SIGINT)
    err = p.communicate(timeout=60)[1]
    assert p.returncode == 128 + signal.SIGINT, err
    partial = tmp_path / "long.npz.partial"
    assert partial.exists(), err
    z = np.load(partial, allow_pickle=False)
    n = len(z["t"])
    assert n > 1000
    for name in z.files:
        assert len(z[name]) == n, name  # every array to the same step
    assert z["t"][0] == 0 and np.all(np.diff(z["t"]) > 0)


def test_a_probe_named_t_and_a_sweep_are_refused(tmp_path):
    d = tmp_path / "t.xml"
    d.write_text('<diagram name="t" rate="100" duration="1"><block name="s" type="Sine"><param name="frequency" value="1"/></block>'
                 '<probe name="t" signal="s.out"/></diagram>')
    r = subprocess.run([EXE, "run", d, "-o", tmp_path / "t.npz"], capture_output=True, text=True)
    assert r.returncode == 2 and "a probe named 't'" in r.stderr, r.stderr
    assert not (tmp_path / "t.npz").exists()
    r = subprocess.run([EXE, "sweep", os.path.join(SOURCE, "examples", "seismic_sos.xml"),
                        "--set", "sus.g_x=1:2:2", "--reduce", "rms", "-o", tmp_path / "s.npz"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "-o FOLDER --format npz" in r.stderr, r.stderr
    assert not (tmp_path / "s.npz").exists()
    for extra in (["--reduce", "rms", "-o", tmp_path / "f"], ["-o", tmp_path / "f.h5"],
                  ["--format", "zip", "-o", tmp_path / "f"]):
        r = subprocess.run([EXE, "sweep", os.path.join(SOURCE, "examples", "seismic_sos.xml"),
                            "--set", "sus.g_x=1:2:2", "--format", "npz", *extra],
                           capture_output=True, text=True)
        assert r.returncode == 2 and "--format" in r.stderr, r.stderr
        assert not (tmp_path / "f").exists() and not (tmp_path / "f.h5").exists()


def test_a_sweeps_member_files_are_the_runs_own(tmp_path):
    """Both formats of a sweep's members against `run` of each member's
    setting and seed: the NumPy archive bit for bit, the CSV file byte for
    byte; with probes of two intervals."""
    d = tmp_path / "d.xml"
    d.write_text('<diagram name="d" rate="256" duration="3"><param name="a" value="1"/>'
                 '<block name="n" type="WhiteNoise"><param name="sigma" value="a"/></block>'
                 '<block name="f" type="Filter"><param name="design" value="zpk([],[5],1,&quot;n&quot;)"/></block>'
                 '<connect from="n.out" to="f.in"/>'
                 '<probe name="n" signal="n.out" every="3"/><probe name="f" signal="f.out"/></diagram>')
    for fmt in ("npz", "csv"):
        out = tmp_path / fmt
        run("sweep", d, "--set", "a=1,2", "--seeds", "2", "--seed", "5", "--format", fmt,
            "-o", out, "--quiet", "-j", "2")
        for m, (a, seed) in enumerate([(1, 5), (1, 6), (2, 5), (2, 6)]):
            alone = tmp_path / f"alone{m}.{fmt}"
            run("run", d, "--set", f"a={a}", "--seed", seed, "-o", alone, "--quiet")
            member = out / f"member_{m:06d}.{fmt}"
            if fmt == "csv":
                assert member.read_bytes() == alone.read_bytes(), m
            else:
                x, y = np.load(member), np.load(alone)
                assert list(x.files) == ["t", "n", "f"] == list(y.files)
                for k in x.files:
                    assert np.array_equal(x[k], y[k]), (m, k)
                assert len(x["n"]) == 256 and len(x["f"]) == 768
        assert (out / "members.csv").exists()
