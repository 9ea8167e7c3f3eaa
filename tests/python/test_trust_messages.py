"""Inputs once accepted silently or blamed on the wrong thing (the third
attack on e2esim): each refused now, exit status 2, one message that names
what is wrong."""

import os
import subprocess

import h5py
import numpy as np
import pytest

EXE = os.environ.get("E2ESIM_EXE", "e2esim")
SOURCE = os.environ.get("E2ESIM_SOURCE_DIR", ".")
DIAGRAM = os.path.join(SOURCE, "examples", "damped_los.xml")


def refused(*args):
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 2, (args, r.returncode, r.stderr)
    assert r.stderr.count("error:") == 1, r.stderr
    return r.stderr


@pytest.fixture(scope="module")
def run_csv(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs") / "d.csv"
    subprocess.run([EXE, "run", DIAGRAM, "-o", out, "--quiet"], check=True)
    return out


def test_empty_values_and_a_segment_of_zero(run_csv, tmp_path):
    assert "--segment" in refused("asd", run_csv, "--segment", "0", "-o", tmp_path / "a.csv")
    assert "--channels: an empty value" in refused("asd", run_csv, "--channels", "",
                                                    "-o", tmp_path / "a.csv")
    assert "--compression: an empty value" in refused("run", DIAGRAM, "--compression", "",
                                                       "-o", tmp_path / "r.h5")
    assert not (tmp_path / "a.csv").exists() and not (tmp_path / "r.h5").exists()


def test_t_is_named_as_the_time(run_csv, tmp_path):
    assert "'t' is the time of the rows, not a signal" in refused(
        "tfestimate", run_csv, "--x", "x", "--y", "t", "-o", tmp_path / "tf.csv")


def test_a_modulators_accuracy_names_itself(tmp_path):
    d = tmp_path / "m.xml"
    for bad in ["0", "1"]:
        d.write_text(f"""<diagram name="m" rate="16384" duration="0.01">
  <block name="l" type="Laser"/>
  <block name="e" type="Modulator"><param name="f_mod" value="1e6"/>
    <param name="depth" value="0.1"/><param name="accuracy" value="{bad}"/></block>
  <block name="p" type="Photodiode"/>
  <connect from="l.out" to="e.in"/><connect from="e.out" to="p.in"/><probe name="P" signal="p.P"/>
</diagram>""")
        err = refused("run", d, "-o", tmp_path / "o.csv")
        assert "m.xml:4: error: block 'e' (Modulator): accuracy" in err, err


@pytest.mark.parametrize("dx,said", [(0.0, "dx = 0"), (-1.0, "dx = -1"),
                                     (float("nan"), "dx = nan"), ("0.001", "dx = a text")])
def test_an_hdf5_sample_spacing_that_is_none_is_described(tmp_path, dx, said):
    f = tmp_path / "x.h5"
    with h5py.File(f, "w") as h:
        h.create_dataset("x", data=np.arange(100.0)).attrs["dx"] = dx
    err = refused("asd", f, "-o", tmp_path / "a.csv")
    assert f"the dataset 'x' has {said}" in err and "positive number of seconds" in err, err


def test_nan_in_hdf5_is_refused_as_in_csv(tmp_path):
    f = tmp_path / "n.h5"
    v = np.sin(np.arange(1000.0))
    v[500] = np.nan
    with h5py.File(f, "w") as h:
        h.create_dataset("x", data=v).attrs["dx"] = 1e-3
    assert "sample 500 of 'x' is nan, not a finite number" in refused("asd", f, "-o",
                                                                     tmp_path / "a.csv")
    assert not (tmp_path / "a.csv").exists()


QUAD = """<diagram name="q" rate="4096" duration="0.01">
  <include file="multistage.xml"/>
  <block name="sus" type="QuadPendulum">{given}</block>
  <probe name="x" signal="sus.x_tm"/>
</diagram>"""


@pytest.mark.parametrize("param,value", [("m3", "-39.6"), ("nw3", "-4"), ("l3", "0"),
                                         ("I2y", "-1e-3")])
def test_a_box_parameter_outside_its_declared_range_names_itself(tmp_path, param, value):
    # Once: m3 = -39.6 blamed 'k_yaw*c*l_wire/(T*n_body)' and nw3 = -4 said
    # "k_pitch must not be negative", both in the box file.
    d = tmp_path / "q.xml"
    d.write_text(QUAD.format(given=""))
    err = refused("modes", d, "--set", f"sus.{param}={value}")
    assert err.startswith(f"e2esim: error: --set sus.{param}: box 'QuadPendulum' parameter "
                          f"'{param}' is "), err
    assert "outside its range (0, inf)" in err, err
    d.write_text(QUAD.format(given=f'\n    <param name="{param}" value="{value}"/>'))
    err = refused("run", d, "-o", tmp_path / "o.csv")
    assert err.startswith(f"{d}:4: error: box 'QuadPendulum' parameter '{param}'"), err
    assert not (tmp_path / "o.csv").exists()


def test_a_range_is_checked_where_it_is_declared(tmp_path):
    for bad, said in [("0, 1", "is not a range"), ("(0, x)", "has an end that is no number"),
                      ("(1, 0)", "holds no value"), ("(0, 1, 2)", "is not a range")]:
        d = tmp_path / "r.xml"
        d.write_text(f"""<diagram name="r" rate="1024" duration="0.01">
  <box name="B"><param name="k" value="1" range="{bad}"/>
    <output name="y"/><block name="c" type="Constant"><param name="value" value="k"/></block>
    <connect from="c.out" to="y"/></box>
  <block name="b" type="B"/><probe name="y" signal="b.y"/>
</diagram>""")
        err = refused("check", d)
        assert err.startswith(f"{d}:2: error: parameter 'k': range=\"{bad}\" {said}"), err
    # Each end open or closed: k = 0 is in [0, 1] and not in (0, 1].
    d.write_text(d.read_text().replace(f'range="{bad}"', 'range="[0, 1]"'))
    assert subprocess.run([EXE, "check", d, "--set", "b.k=0"], capture_output=True).returncode == 0
    d.write_text(d.read_text().replace('range="[0, 1]"', 'range="(0, 1]"'))
    assert "'k' is 0 in 'b', outside its range (0, 1]" in refused("check", d, "--set", "b.k=0")


def test_a_state_space_file_with_a_number_beyond_a_double(tmp_path):
    f = tmp_path / "ss.json"
    f.write_text('{"rate": 1024,\n "A": [[0.5]], "B": [[1]],\n "C": [[1e400]], "D": [[0]]}\n')
    d = tmp_path / "s.xml"
    d.write_text(f"""<diagram name="s" rate="1024" duration="0.01">
  <block name="u" type="Constant"><param name="value" value="1"/></block>
  <block name="ss" type="StateSpace"><param name="file" value="{f}"/></block>
  <connect from="u.out" to="ss.in1"/><probe name="y" signal="ss.out1"/>
</diagram>""")
    err = refused("run", d, "-o", tmp_path / "o.csv")
    assert f"(StateSpace): {f}:3: the number 1e400 is beyond the range of a double" in err, err


def test_an_hdf5_file_whose_filter_this_hdf5_lacks_names_the_plugin(tmp_path):
    f = tmp_path / "r.h5"
    r = subprocess.run([EXE, "run", DIAGRAM, "-o", f, "--compression", "lz4", "--quiet"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip("no LZ4 plugin here: " + r.stderr)
    env = dict(os.environ, HDF5_PLUGIN_PATH=str(tmp_path / "no-plugins"))
    r = subprocess.run([EXE, "asd", f, "-o", tmp_path / "a.csv"], capture_output=True, text=True,
                       env=env)
    assert r.returncode != 0 and r.stderr.count("error:") == 1, r.stderr
    assert "compressed with the LZ4 filter (filter 32004), which this HDF5 does not have; " \
           "install Debian's hdf5-filter-plugin" in r.stderr, r.stderr


def test_modes_the_rate_puts_within_rounding_of_one_are_refused_or_said():
    # The quad's modes at 1e12 Hz were once printed 5e-4 off, and called
    # marginally stable; rounding moves them by 30% there.
    quad = os.path.join(SOURCE, "examples", "quad_seismic.xml")
    err = refused("modes", quad, "--rate", "1e12")
    assert err.startswith("e2esim: error: --rate: at 1e+12 Hz the eigenvalues of 12 modes"), err
    assert "within rounding of z = 1; analyse at a lower rate" in err, err
    # At 1e9 Hz they hold to about 2e-4: printed, and said.
    r = subprocess.run([EXE, "modes", quad, "--rate", "1e9", "--json"], capture_output=True,
                       text=True)
    assert r.returncode == 0 and "e2esim: warning: the eigenvalues of 12 modes" in r.stderr
    import json
    got = json.loads(r.stdout)["modes"]
    # Against 1e6 Hz, where rounding leaves them whole (the loop's delay of
    # one sample moves them by ~1e-6 from one rate to the other).
    want = json.loads(subprocess.run([EXE, "modes", quad, "--json", "--rate", "1e6"],
                                     capture_output=True, text=True, check=True).stdout)["modes"]
    assert len(got) == len(want) == 12
    for g, w in zip(got, want):
        assert 1e-6 < g["uncertainty"] < 1e-2 and w["uncertainty"] < 1e-6
        assert abs(g["f_hz"] - w["f_hz"]) <= max(g["uncertainty"], 1e-5) * w["f_hz"]


def test_the_uncertainties_the_docs_quote():
    # docs/analysis.md, "modes": the quad holds its modes to 1e-6 at 1e7 Hz,
    # to ~2e-4 at 1e9 Hz, and moves them by 30% at 1e12 Hz; the PRFPMI's
    # repeated modes hold to 4e-3 at the example's own rate.
    import json
    quad = os.path.join(SOURCE, "examples", "quad_seismic.xml")
    def worst(*args):
        r = subprocess.run([EXE, "modes", *args, "--json"], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        return max(m["uncertainty"] for m in json.loads(r.stdout)["modes"]), r.stderr
    u, err = worst(quad, "--rate", "1e7")
    assert u < 1e-6 and "warning" not in err
    u, err = worst(quad, "--rate", "1e9")
    assert 1e-4 < u < 3e-4, u
    assert "known only to 3.0e-01" in refused("modes", quad, "--rate", "1e12")
    u, err = worst(os.path.join(SOURCE, "examples", "prfpmi_lock.xml"))
    assert 3.5e-3 < u < 5e-3 and "known only to 4.2e-03 relative" in err, (u, err)


@pytest.mark.parametrize("ext", ["h5", "json"])
def test_a_linearize_that_cannot_be_written_names_its_target_and_why(tmp_path, ext):
    # Once the HDF5 message named the temporary file and left the reason to
    # guess. A file-size limit stands for a full disk (both are said).
    import resource
    out = tmp_path / f"ss.{ext}"
    quad = os.path.join(SOURCE, "examples", "quad_seismic.xml")
    r = subprocess.run([EXE, "linearize", quad, "-o", out], capture_output=True, text=True,
                       preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (2000, 2000)))
    assert r.returncode == 1 and r.stderr.count("error:") == 1, r.stderr
    assert f"cannot write '{out}': File too large" in r.stderr or \
        f"cannot write {out}: File too large" in r.stderr, r.stderr
    assert list(tmp_path.iterdir()) == []


def test_settings_are_named_in_each_front_ends_words(tmp_path):
    # The engine says which setting of the run is wrong ("set NAME",
    # "probes X"); the command line words it --set NAME, Python set['NAME']
    # (docs/architecture.md). Once the engine wrote "--set" itself and the
    # Python module rewrote it.
    import e2esim
    err = refused("run", DIAGRAM, "-o", tmp_path / "o.csv", "--set", "nope=1")
    assert err.startswith("e2esim: error: --set nope: the diagram has no parameter 'nope'"), err
    with pytest.raises(e2esim.Error) as e:
        e2esim.load(DIAGRAM, set={"nope": 1})
    assert str(e.value) == "error: set['nope']: the diagram has no parameter 'nope'"
    err = refused("run", DIAGRAM, "-o", tmp_path / "o.csv", "--probe", "nothing.out")
    assert err.startswith("e2esim: error: --probe nothing.out: probe of a missing signal"), err
    with pytest.raises(e2esim.Error) as e:
        e2esim.load(DIAGRAM).run(probes=["nothing.out"], duration=0.1)
    assert str(e.value).startswith("error: probes 'nothing.out': probe of a missing signal")
