"""The docs describe the present: the README is a newcomer's path whose Python example
runs as written, links resolve, and no history is kept in them (git keeps it)."""

from __future__ import annotations

import re

import pytest

from tests.conftest import ROOT

DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def test_the_readme_is_short_and_starts_with_the_two_commands():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert len(lines) <= 250
    head = "\n".join(lines[:6])
    assert "make study" in head and "make test" in head


@pytest.mark.parametrize("path", DOCS, ids=lambda p: p.name)
def test_no_history_in_the_docs(path):
    text = path.read_text()
    for pattern in (r"\bsession\b", r"\bsessions\b", r"\bissue \d+", r"\(issue \d+\)"):
        assert not re.search(pattern, text, re.IGNORECASE), (path.name, pattern)


@pytest.mark.parametrize("path", DOCS, ids=lambda p: p.name)
def test_every_relative_link_resolves(path):
    for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", path.read_text()):
        if "://" in target:
            continue
        assert (path.parent / target).exists(), (path.name, target)


def test_the_readme_python_example_runs_as_written(tmp_path, monkeypatch):
    text = (ROOT / "README.md").read_text()
    (block,) = re.findall(r"```python\n(.*?)```", text, re.S)
    (tmp_path / "scenarios").symlink_to(ROOT / "scenarios")
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile(block, "README.md", "exec"), namespace)
    assert namespace["again"].best == namespace["result"].best
    assert namespace["again"].objective == namespace["result"].objective
    assert (tmp_path / "heavier.mcap").is_file() and (tmp_path / "again.mcap").is_file()
