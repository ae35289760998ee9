"""Hostile inputs and interrupted work: each refused in one line, or survived, at its root."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from playground.cache import cache_dir


def test_the_tests_use_a_temporary_cache(tmp_path_factory):
    """The conftest fixture points the cache at this session's temporary folder, for subprocesses too."""
    base = tmp_path_factory.getbasetemp().resolve()
    here = cache_dir().resolve()
    assert base in here.parents, here
    assert Path.home().resolve() / ".cache" not in here.parents
    child = subprocess.run([sys.executable, "-c", "from playground.cache import cache_dir; print(cache_dir())"],
                           capture_output=True, text=True, env=dict(os.environ), check=True, timeout=60)
    assert Path(child.stdout.strip()).resolve() == here
