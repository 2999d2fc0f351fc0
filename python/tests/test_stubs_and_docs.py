"""The type stubs describe the native module as it is, the package type-checks against
them, and the docstring examples run."""

from __future__ import annotations

import doctest
import subprocess
import sys
import warnings

import auvpf


def mypy(*args: str) -> subprocess.CompletedProcess:
    # mypy is installed by the test command; a missing mypy fails here, loudly.
    return subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True,
                          timeout=600)


def test_stubs_match_the_native_module():
    p = mypy("mypy.stubtest", "auvpf._native")
    assert p.returncode == 0, p.stdout + p.stderr


def test_the_package_type_checks_strictly_against_its_stubs():
    p = mypy("mypy", "--strict", "--no-incremental", "-p", "auvpf")
    assert p.returncode == 0, p.stdout + p.stderr


def test_docstring_examples_run():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", auvpf.ScenarioWarning)
        result = doctest.testmod(auvpf)
    assert result.attempted >= 5 and result.failed == 0, result


def test_every_public_name_is_documented():
    for name in auvpf.__all__:
        obj = getattr(auvpf, name)
        assert (obj.__doc__ or "").strip(), name
    for cls in (auvpf.Scenario, auvpf.Controller, auvpf.Navigator, auvpf.Supervisor):
        for attr in dir(cls):
            if not attr.startswith("_"):
                assert (getattr(cls, attr).__doc__ or "").strip(), f"{cls.__name__}.{attr}"


def test_the_readme_installs_pandas_where_its_snippet_calls_to_pandas():
    """Issue 30, item 4: pandas is an extra; the README's to_pandas() line must follow an
    install that has it, and to_pandas() without pandas names the extra."""
    from conftest import REPO

    readme = (REPO / "README.md").read_text()
    python = readme[readme.index("\n## Python\n"):]
    snippet = python.index(".to_pandas()")
    install = python[:snippet].rfind("pip install")
    assert install >= 0 and "./python[pandas]" in python[install:snippet], python[:snippet]


def test_to_pandas_without_pandas_names_the_extra(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "pandas", None)  # `import pandas` raises ImportError
    r = auvpf.run("uncertain", set={"duration": 0.1})
    try:
        r.to_pandas()
    except ImportError as e:
        assert "./python[pandas]" in str(e) and "pip install" in str(e), str(e)
    else:
        raise AssertionError("to_pandas() without pandas did not raise")
