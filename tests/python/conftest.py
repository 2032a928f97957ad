# SPDX-License-Identifier: GPL-3.0-or-later
"""Fixtures of the hevctl Python tests: the built hevctl program (HEVCTL_BINARY, set by ctest)
to compare the module's results with the CLI's --json documents, and the source tree."""

import json
import math
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("HEVCTL_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))


class Cli:
    """Runs `hevctl ARGS...` and returns its exit code, stdout and stderr."""

    def __init__(self, binary):
        self.binary = binary

    def run(self, *args, expect=0):
        p = subprocess.run([self.binary, *map(str, args)], capture_output=True, text=True,
                           cwd=SOURCE_DIR, check=False)
        expected = expect if isinstance(expect, tuple) else (expect,)
        assert p.returncode in expected, (args, p.returncode, p.stderr)
        return p

    def json(self, *args, expect=0):
        return json.loads(self.run(*args, "--json", expect=expect).stdout)

    def error(self, *args):
        """The one-line message of a bad-input run (exit 2), without the 'hevctl: ' prefix."""
        line = self.run(*args, expect=2).stderr.strip().splitlines()[-1]
        prefix = "hevctl: "
        return line[len(prefix):] if line.startswith(prefix) else line


@pytest.fixture(scope="session")
def cli():
    binary = os.environ.get("HEVCTL_BINARY")
    if not binary:
        pytest.fail("HEVCTL_BINARY is not set (ctest sets it to the built hevctl)")
    return Cli(binary)


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


def same(ours, theirs):
    """A Python value equal to a JSON document's: None for inf/NaN, as the CLI writes."""
    if isinstance(ours, float) and not math.isfinite(ours):
        return theirs is None
    if theirs is None:
        return ours is None
    return ours == theirs
