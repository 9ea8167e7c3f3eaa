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
                       (["--set", "sus.g_x=1,2", "--members", "7:9"], "goes past the last member")]:
        r = mpirun("sweep", SEISMIC, "--quiet", *args, "-o", str(tmp_path / "x.h5"))
        assert r.returncode == 2, (args, r.stderr)
        assert r.stderr.count(says) == 1, r.stderr


LONG = """<diagram name="w" rate="16384" duration="1000">
  <block name="n" type="WhiteNoise"/>
  <block name="g" type="Gain"><param name="k" value="2"/></block>
  <connect from="n.out" to="g.in"/>
  <probe name="a" signal="n.out"/><probe name="b" signal="g.out"/>
</diagram>"""


WHOLE = {}


def whole_sweep(factory, xml, args):
    # The sweep never interrupted, run once for all the cases.
    if "path" not in WHOLE:
        WHOLE["path"] = factory.mktemp("whole") / "whole.h5"
        r = subprocess.run([EXE, *args, "-j", "2", "-o", str(WHOLE["path"])],
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
    return WHOLE["path"]


def rank_pid(job, rank):
    # The process of MPI rank `rank` under mpirun `job` (its environment says).
    import time
    for _ in range(500):
        for entry in os.listdir("/proc"):
            if not entry.isdigit():
                continue
            try:
                with open(f"/proc/{entry}/environ", "rb") as f:
                    env = f.read().split(b"\0")
                with open(f"/proc/{entry}/stat") as f:
                    parent = int(f.read().rsplit(")", 1)[1].split()[1])
            except OSError:
                continue
            if parent == job.pid and f"OMPI_COMM_WORLD_RANK={rank}".encode() in env:
                return int(entry)
        time.sleep(0.01)
    raise AssertionError(f"no rank {rank} under mpirun")


@pytest.mark.parametrize("target,signo", [("mpirun", "SIGINT"), ("mpirun", "SIGTERM"),
                                          (1, "SIGTERM"), (0, "SIGINT"), (1, "SIGKILL")])
def test_a_signal_or_a_killed_rank_stops_the_sweep_saying_so(tmp_path, tmp_path_factory, target,
                                                            signo):
    # However the job is stopped — Ctrl-C or SIGTERM to mpirun (which passes
    # SIGTERM to every rank), a signal to one rank, a rank killed outright —
    # the job ends within seconds, with a nonzero status and one error line,
    # the file's status says "interrupted by" the signal, and --resume
    # completes it to the members of a sweep never interrupted.
    import signal
    import time
    xml = tmp_path / "long.xml"
    xml.write_text(LONG)
    out = tmp_path / "stopped.h5"
    args = ["sweep", str(xml), "--seeds", "12", "--reduce", "rms", "--quiet"]
    job = subprocess.Popen(["mpirun", *ROOT, "-n", "3", MPI_EXE, *args, "-o", str(out)],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    pid = job.pid if target == "mpirun" else rank_pid(job, target)
    for _ in range(1000):
        if out.exists():
            break
        time.sleep(0.01)
    time.sleep(1.0)
    os.kill(pid, getattr(signal, signo))
    try:
        _, err = job.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        job.kill()
        job.communicate()
        pytest.fail("the job was still running 20 s after the signal")
    assert job.returncode != 0, err
    # A signalled rank's status is a plain sweep's, 128 + the signal; a
    # signalled mpirun ends with 1, Open MPI's rule (docs/sweeps.md).
    if target == "mpirun":
        assert job.returncode == 1, err
    elif signo != "SIGKILL":
        assert job.returncode == 128 + getattr(signal, signo), (job.returncode, err)
    assert "e2esim-mpi: error:" in err or "e2esim: error: stopped by" in err, err
    with h5py.File(out, "r", locking=False) as f:
        status = f.attrs["status"]
        done = int((f["members/status"][()] == 1).sum())
    # mpirun passes SIGTERM to the ranks, and ends them so when one is killed
    passed = "SIGTERM" if target == "mpirun" or signo == "SIGKILL" else signo
    assert status.startswith("interrupted by " + passed), status
    assert done < 12, status  # stopped before the end
    r = subprocess.run([EXE, *args, "-j", "2", "--resume", "-o", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    a, b = datasets(out), datasets(whole_sweep(tmp_path_factory, xml, args))
    assert (a["members/status"] == 1).all()
    for name in ("rms/a", "rms/b"):
        assert np.array_equal(a[name], b[name]), name


def test_a_failed_write_ends_the_job_with_a_readable_file(tmp_path):
    # Past a file-size limit (a full disk alike) rank 0 says so once and ends
    # the job; the file opens, holds the members written and says "failed"
    # (the job aborted, and the file was left "running" or unreadable).
    xml = tmp_path / "w.xml"
    xml.write_text(LONG.replace('duration="1000"', 'duration="10"'))
    out = tmp_path / "limited.h5"
    cmd = " ".join(["ulimit -f 20000;", "mpirun", *ROOT, "-n", "2", MPI_EXE, "sweep", str(xml),
                    "--seeds", "20", "--quiet", "-o", str(out)])
    r = subprocess.run(["bash", "-c", cmd], capture_output=True, text=True, timeout=300)
    assert r.returncode != 0
    assert r.stderr.count("e2esim-mpi: error: cannot write member") == 1, r.stderr
    assert "File too large" in r.stderr, r.stderr
    with h5py.File(out, "r") as f:
        assert f.attrs["status"].startswith("failed: cannot write member"), f.attrs["status"]
        done = f["members/status"][()] == 1
        assert 0 < done.sum() < 20
        assert sorted(int(k) for k in f["runs"]) == [int(m) for m in np.flatnonzero(done)]
