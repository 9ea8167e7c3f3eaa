"""tools/foton-check, the independent check of e2esim's reading of foton
design strings (its own parser of the stored sections, its own rounding
bound, e2esim through the Python module): on the test corpus every design
is the same or within rounding, and a changed design is found."""

import glob
import os
import subprocess
import sys

SOURCE = os.environ.get("E2ESIM_SOURCE_DIR", ".")
CHECK = os.path.join(SOURCE, "tools", "foton-check")


def check(*files):
    return subprocess.run([sys.executable, CHECK, "-v", *map(str, files)], capture_output=True,
                          text=True)


def test_the_corpus_is_same_or_within_rounding():
    r = check(*sorted(glob.glob(os.path.join(SOURCE, "tests", "data", "foton", "*.txt"))))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "242 designs: 239 same, 3 within rounding (100.00% together), 0 different, " \
           "0 refused" in r.stdout, r.stdout


def test_a_changed_design_is_different(tmp_path):
    src = os.path.join(SOURCE, "tests", "data", "foton", "K1VISPRM_gas_excerpt.txt")
    text = open(src).read().replace("PRM_BF_DAMP_GAS 7 gain(3)", "PRM_BF_DAMP_GAS 7 gain(3.0001)")
    f = tmp_path / "changed.txt"
    f.write_text(text)
    r = check(f)
    assert r.returncode == 1
    assert "different by 3.3e-05" in r.stdout and "FM8 gain(3.0001)" in r.stdout, r.stdout
    assert "9 same, 0 within rounding, 1 different, 0 refused" in r.stdout, r.stdout
