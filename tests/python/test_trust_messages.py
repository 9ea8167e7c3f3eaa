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
