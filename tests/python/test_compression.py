"""run and sweep --compression: what h5py reads (with hdf5plugin for lz4 and
blosc, as docs/guide.md says) equals the run's CSV bit for bit."""

import csv
import os
import subprocess

import h5py
import hdf5plugin  # noqa: F401  (registers the LZ4 and Blosc filters with h5py)
import numpy as np
import pytest

EXE = os.environ.get("E2ESIM_EXE", "e2esim")
SOURCE = os.environ.get("E2ESIM_SOURCE_DIR", ".")
DIAGRAM = os.path.join(SOURCE, "examples", "seismic_sos.xml")


def cli(*args):
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


def columns(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[j]) for r in rows[1:]]) for j, name in enumerate(rows[0])}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("codecs")
    cli("run", DIAGRAM, "--duration", 20, "--quiet", "-o", d / "run.csv")
    for codec in ("gzip", "lz4", "blosc", "none"):
        cli("run", DIAGRAM, "--duration", 20, "--quiet", "--compression", codec, "-o",
            d / f"{codec}.h5")
    return d


@pytest.mark.parametrize("codec,filter_id", [("gzip", "gzip"), ("lz4", "32004"),
                                             ("blosc", "32001"), ("none", None)])
def test_each_codec_reads_back_as_the_csv(runs, codec, filter_id):
    csv_columns = columns(runs / "run.csv")
    with h5py.File(runs / f"{codec}.h5", "r") as f:
        assert set(f.keys()) == set(csv_columns) - {"t"}
        for name in f:
            data = f[name][()]
            assert data.dtype == np.float64
            assert np.array_equal(data.view(np.uint64), csv_columns[name].view(np.uint64)), name
            filters = f[name]._filters
            if filter_id is None:
                assert filters == {}
            else:
                assert filter_id in filters and "shuffle" in filters


def test_a_sweeps_members_with_lz4(tmp_path):
    cli("sweep", DIAGRAM, "--duration", 5, "--seeds", 2, "-j", 2, "--quiet", "--compression",
        "lz4", "-o", tmp_path / "s.h5")
    cli("run", DIAGRAM, "--duration", 5, "--seed", 1, "--quiet", "-o", tmp_path / "one.csv")
    one = columns(tmp_path / "one.csv")
    with h5py.File(tmp_path / "s.h5", "r") as f:
        member = f["runs/000001"]
        for name in member:
            assert "32004" in member[name]._filters
            assert np.array_equal(member[name][()], one[name]), name
