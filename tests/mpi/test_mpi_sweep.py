"""e2esim-mpi on 2 ranks gives the threaded sweep's file bit for bit, and
refuses bad input with one message and exit status 2 (run by ctest with
E2ESIM_EXE, E2ESIM_MPI_EXE and E2ESIM_SOURCE_DIR set)."""

import os
import subprocess

import h5py
import numpy as np
import pytest

EXE = os.environ["E2ESIM_EXE"]
MPI_EXE = os.environ["E2ESIM_MPI_EXE"]
SRC = os.environ["E2ESIM_SOURCE_DIR"]
SEISMIC = os.path.join(SRC, "examples", "seismic_sos.xml")
ROOT = ["--allow-run-as-root", "--oversubscribe"] if os.geteuid() == 0 else ["--oversubscribe"]


def mpirun(*args, ranks=2):
    return subprocess.run(["mpirun", *ROOT, "-n", str(ranks), MPI_EXE, *args],
                          capture_output=True, text=True, timeout=300)


def datasets(path):
    out = {}
    with h5py.File(path) as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return out


@pytest.mark.parametrize("reduce", ["none", "asd"])
def test_two_ranks_give_the_threaded_sweep_bit_for_bit(tmp_path, reduce):
    args = ["sweep", SEISMIC, "--duration", "6", "--set", "sus.g_x=0.5:2:3", "--seeds", "3",
            "--reduce", reduce, "--segment", "512", "--quiet"]
    r = mpirun(*args, "-o", str(tmp_path / "mpi.h5"))
    assert r.returncode == 0, r.stderr
    t = subprocess.run([EXE, *args, "-j", "2", "-o", str(tmp_path / "threads.h5")],
                       capture_output=True, text=True)
    assert t.returncode == 0, t.stderr
    a, b = datasets(tmp_path / "mpi.h5"), datasets(tmp_path / "threads.h5")
    assert sorted(a) == sorted(b)
    for name in a:
        if name == "members/seconds":
            continue  # wall times
        if a[name].dtype.kind == "f":
            assert np.array_equal(a[name], b[name], equal_nan=True), name
        else:
            assert list(a[name]) == list(b[name]), name
    assert (a["members/status"] == 1).all()


def test_bad_input_is_one_message_and_exit_two(tmp_path):
    for args, says in [(["--set", "k=1:2"], "a range is a:b:n"),
                       (["--set", "sus.g_q=1,2"], "no parameter 'g_q'"),
                       (["--set", "sus.g_x=1,2", "--members", "7:9"], "holds no member")]:
        r = mpirun("sweep", SEISMIC, "--quiet", *args, "-o", str(tmp_path / "x.h5"))
        assert r.returncode == 2, (args, r.stderr)
        assert r.stderr.count(says) == 1, r.stderr
