"""e2esim asd, csd, coherence and tfestimate against scipy.signal on the same
data and options (written by numpy, read back by e2esim from CSV and HDF5)."""

import csv
import io
import os
import subprocess

import h5py
import numpy as np
import pytest
from scipy import signal

EXE = os.environ.get("E2ESIM_EXE", "e2esim")
RATE = 256.0


def cli(*args, ok=True):
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    if ok:
        assert r.returncode == 0, r.stderr
    return r


def table(text):
    rows = list(csv.reader(io.StringIO(text)))
    return {name: np.array([float(r[j]) for r in rows[1:]]) for j, name in enumerate(rows[0])}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """Two signals: x white noise plus a line, y x through a filter plus noise;
    as a run's CSV and as a run's HDF5 file."""
    rng = np.random.default_rng(7)
    n = 6000
    t = np.arange(n) / RATE
    x = rng.normal(size=n) + 0.5 * np.sin(2 * np.pi * 20.5 * t) + 0.01 * t
    b, a = signal.butter(3, 0.2)
    y = signal.lfilter(b, a, x) + 0.1 * rng.normal(size=n)
    d = tmp_path_factory.mktemp("spectra")
    path = d / "run.csv"
    with open(path, "w") as f:
        f.write("t,x,y\n")
        for k in range(n):
            f.write(f"{t[k]!r},{x[k]!r},{y[k]!r}\n")
    h5 = d / "run.h5"
    with h5py.File(h5, "w") as f:
        for name, v in (("x", x), ("y", y)):
            f.create_dataset(name, data=v).attrs["dx"] = 1 / RATE
    return path, h5, x, y


# (e2esim options, scipy keyword arguments)
CASES = [
    ([], dict(nperseg=512)),
    (["--window", "hamming", "--overlap", "0.25"], dict(nperseg=512, window="hamming",
                                                           noverlap=128)),
    (["--window", "blackman", "--detrend", "linear"], dict(nperseg=512, window="blackman",
                                                            detrend="linear")),
    (["--window", "rect", "--detrend", "none", "--overlap", "0"],
     dict(nperseg=512, window="boxcar", detrend=False, noverlap=0)),
    (["--average", "median"], dict(nperseg=512, average="median")),
    (["--average", "median", "--segment", "256", "--overlap", "0.75"],
     dict(nperseg=256, noverlap=192, average="median")),
]


def close(got, want, rtol=1e-12):
    scale = np.max(np.abs(want))
    assert np.all(np.abs(got - want) <= rtol * np.maximum(np.abs(want), 1e-6 * scale)), (
        np.max(np.abs(got - want) / np.maximum(np.abs(want), 1e-6 * scale)))


@pytest.mark.parametrize("options,kw", CASES)
def test_asd_csd_coherence_tfestimate_are_scipys(run, options, kw):
    path, h5, x, y = run
    seg = ["--segment", str(kw["nperseg"])] if "--segment" not in options else []
    args = [*seg, *options]
    f, pxx = signal.welch(x, fs=RATE, **kw)
    got = table(cli("asd", path, *args).stdout)
    assert np.array_equal(got["f"], f)
    close(got["x"], np.sqrt(pxx))
    _, pxy = signal.csd(x, y, fs=RATE, **kw)
    c = table(cli("csd", path, "--x", "x", "--y", "y", *args).stdout)
    close(c["re"] + 1j * c["im"], pxy)
    if kw.get("average", "mean") == "mean":  # scipy's coherence averages by the mean
        _, coh = signal.coherence(x, y, fs=RATE, **kw)
        close(table(cli("coherence", path, "--x", "x", "--y", "y", *args).stdout)["coherence"],
              coh)
    _, pyy = signal.welch(y, fs=RATE, **kw)
    h = table(cli("tfestimate", path, "--x", "x", "--y", "y", *args).stdout)
    close(h["re"] + 1j * h["im"], pxy / pxx)
    # The HDF5 file of the same run gives the same numbers, bit for bit.
    assert cli("asd", h5, *args).stdout == cli("asd", path, *args).stdout


def test_settle_prewhitening_and_cumulative_rms(run):
    path, _, x, _ = run
    # --settle drops the first seconds: scipy on the rest.
    drop = int(round(2.0 * RATE))
    f, pxx = signal.welch(x[drop:], fs=RATE, nperseg=512)
    got = table(cli("asd", path, "--segment", 512, "--settle", 2, "--channels", "x").stdout)
    close(got["x"], np.sqrt(pxx))
    # --prewhiten 2: the second differences' density over |1 - e^(-iw)|^4.
    d2 = np.diff(x, 2)
    f2, p2 = signal.welch(d2, fs=RATE, nperseg=512)
    w = (2 * np.sin(np.pi * f2[1:] / RATE)) ** 4
    pw = table(cli("asd", path, "--segment", 512, "--prewhiten", 2, "--rms").stdout)
    close(pw["x"], np.sqrt(p2[1:] / w))
    # The cumulative RMS, from the top: sqrt of the sum of density·df from
    # each bin up.
    df = f2[1] - f2[0]
    want = np.sqrt(np.cumsum((p2[1:] / w)[::-1])[::-1] * df)
    close(pw["x_rms"], want)


def test_bad_requests_are_one_message(run):
    path, h5, _, _ = run
    for args, says in [(["asd", path, "--average", "mode"], "unknown average 'mode'"),
                       (["asd", path, "--detrend", "quadratic"], "unknown detrend 'quadratic'"),
                       (["asd", path, "--settle", "1e9"], "fewer than 8 samples"),
                       (["asd", path, "--prewhiten", "9"], "from 0 to 8"),
                       (["asd", path, "--channels", "z"], "no column 'z'"),
                       (["asd", h5, "--channels", "z"], "no dataset 'z'"),
                       (["csd", path, "--x", "x", "--y", "w"], "no column 'w'")]:
        r = cli(*args, ok=False)
        assert r.returncode == 2, (args, r.stderr)
        assert says in r.stderr, (args, r.stderr)
        assert r.stdout == ""


def test_band_rms_is_the_sum_of_the_density_over_the_band(run):
    path, _, x, y = run
    f, pxx = signal.welch(x, fs=RATE, nperseg=512)
    sel = (f >= 10) & (f <= 30)
    want = np.sqrt(np.sum(pxx[sel]) * (f[1] - f[0]))
    out = cli("asd", path, "--segment", 512, "--band", "10:30", "--channels", "x").stdout
    assert out.startswith("x: RMS from 10 to 30 Hz: ")
    got = float(out.split(": ")[-1])
    assert abs(got - want) <= 1e-12 * want
    r = cli("asd", path, "--band", "30:10", ok=False)
    assert r.returncode == 2 and "is not a band" in r.stderr
