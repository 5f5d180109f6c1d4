"""Shared by the Python module's tests (tests/python/CMakeLists.txt runs them through CTest).

A run in which nothing failed and something skipped (a GL backend that is missing, a module
built without the renderer) exits with 77, which CTest reports as skipped (SKIP_RETURN_CODE,
as for the Catch2 tests' GUST_SKIP): a missing backend is never counted as a pass.
"""
import os
import subprocess
import sys

import pytest

SKIP_EXIT_CODE = 77
SOURCE_DIR = os.environ.get("GUST_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
GUST_EXE = os.environ.get("GUST_EXE", os.path.join(SOURCE_DIR, "build", "bin", "gust"))

_outcomes = {"skipped": 0, "failed": 0}


def pytest_runtest_logreport(report):
    if report.skipped:
        _outcomes["skipped"] += 1
    elif report.failed:
        _outcomes["failed"] += 1


def pytest_sessionfinish(session, exitstatus):
    if exitstatus == 0 and _outcomes["skipped"] > 0 and _outcomes["failed"] == 0:
        session.exitstatus = SKIP_EXIT_CODE


def scene_path(*parts):
    return os.path.join(SOURCE_DIR, *parts)


def run_gust(*args, check=True):
    """Runs the gust executable; returns the CompletedProcess (text)."""
    done = subprocess.run([GUST_EXE, *map(str, args)], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"gust {' '.join(map(str, args))} exited {done.returncode}:\n"
                             f"{done.stderr}")
    return done


@pytest.fixture(scope="session")
def gust_module():
    import gust
    return gust
