"""Starting e2esim serve in a folder for a test, and asking it things."""
import json
import os
import re
import shutil
import subprocess
import urllib.error
import urllib.request

EXE = os.environ.get("E2ESIM_EXE", "build/tools/e2esim")
SOURCE = os.environ.get("E2ESIM_SOURCE_DIR", ".")


class Server:
    """e2esim serve in `folder`: by default with arm_lock.xml and its box
    copied there, opening arm_lock.xml; `diagram=None` copies nothing."""

    def __init__(self, folder, diagram="arm_lock.xml", preexec=None):
        self.folder = str(folder)
        if diagram == "arm_lock.xml":
            shutil.copy(os.path.join(SOURCE, "examples", "arm_lock.xml"), self.folder)
            shutil.copy(os.path.join(SOURCE, "boxes", "arm_cavity.xml"), self.folder)
        self.process = subprocess.Popen(
            [EXE, "serve"] + ([diagram] if diagram else []), cwd=self.folder,
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=preexec)
        self.process.stdout.readline()  # e2esim serve: FOLDER
        line = self.process.stdout.readline().strip()
        opened = "&file=" + re.escape(diagram) if diagram else ""
        match = re.fullmatch(r"http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]{48})" + opened, line)
        assert match, line
        self.address = line
        self.port = int(match.group(1))
        self.token = match.group(2)

    def url(self, path):
        return f"http://127.0.0.1:{self.port}{path}"

    def get(self, path, headers=None, token=True):
        headers = dict(headers or {})
        if token:
            headers.setdefault("X-E2esim-Token", self.token)
        request = urllib.request.Request(self.url(path), headers=headers)
        try:
            with urllib.request.urlopen(request, timeout=20) as r:
                return r.status, r.read().decode()
        except urllib.error.HTTPError as e:
            with e:
                return e.code, e.read().decode()

    def post(self, path, body):
        request = urllib.request.Request(
            self.url(path), data=json.dumps(body).encode(), method="POST",
            headers={"X-E2esim-Token": self.token, "Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(request, timeout=20) as r:
                return r.status, json.loads(r.read().decode())
        except urllib.error.HTTPError as e:
            with e:
                return e.code, json.loads(e.read().decode())

    def close(self):
        self.process.terminate()
        status = self.process.wait(timeout=20)
        self.process.stdout.close()
        self.process.stderr.close()
        return status
