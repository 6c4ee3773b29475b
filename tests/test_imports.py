"""Every module of ``suspga.linkage``, and the packages it and the scenario loader import
one another through, imports first, on its own, in a fresh interpreter: what the MJCF
READMEs and docs do (``from suspga.linkage import hardpoints, ride``) works whatever was
imported before (no import cycle that only one order survives)."""

from __future__ import annotations

import pkgutil
import subprocess
import sys

import suspga.linkage
from tests.conftest import ROOT

MODULES = sorted(
    {m.name for m in pkgutil.walk_packages(suspga.linkage.__path__, "suspga.linkage.")}
    | {"suspga.linkage", "suspga.reference.linkage", "suspga.vehicles", "suspga.config"}
)


def test_every_module_imports_first_on_its_own():
    script = (
        "import importlib, subprocess, sys\n"
        "bad = []\n"
        "for name in sys.argv[1:]:\n"
        "    r = subprocess.run([sys.executable, '-c', f'import {name}'], capture_output=True,\n"
        "                       text=True)\n"
        "    if r.returncode:\n"
        "        bad.append((name, r.stderr.strip().splitlines()[-1]))\n"
        "print(bad)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script, *MODULES], capture_output=True, text=True, cwd=ROOT,
        timeout=600,
    )  # fmt: skip
    assert len(MODULES) > 8
    assert done.stdout.strip() == "[]", done.stdout
