"""Every XML file of the repository (diagrams, the box library, test data)
is well-formed for an independent parser (Python's expat), not only for
e2esim's own reader: XML forbids, among others, two dashes in a row inside
a comment, which pugixml lets pass."""

import os
import subprocess
import xml.dom.minidom

SOURCE = os.environ.get("E2ESIM_SOURCE_DIR", ".")


def xml_files():
    listed = subprocess.run(["git", "-C", SOURCE, "ls-files", "*.xml"], capture_output=True,
                            text=True)
    if listed.returncode == 0 and listed.stdout.strip():
        return listed.stdout.split()
    found = []  # not a git checkout: the folders that hold them
    for top in ["examples", "boxes", "tests", "docs"]:
        for root, _, files in os.walk(os.path.join(SOURCE, top)):
            found += [os.path.relpath(os.path.join(root, f), SOURCE) for f in files
                      if f.endswith(".xml")]
    return found


def test_every_xml_file_is_well_formed():
    files = [f for f in xml_files() if "/fuzz/" not in f]  # fuzz inputs are malformed on purpose
    assert len(files) >= 20, files
    bad = []
    for f in files:
        try:
            xml.dom.minidom.parse(os.path.join(SOURCE, f))
        except Exception as e:  # expat's ExpatError, with line and column
            bad.append(f"{f}: {e}")
    assert not bad, "\n".join(bad)
