"""The examples in the docstrings and the README run and say what they claim."""
import doctest
import pathlib
import re

import pytest

import wheelset
from wheelset import _dynamics, _model, mbs

README = pathlib.Path(__file__).resolve().parent.parent / "README.md"


@pytest.mark.parametrize("module", [wheelset, _model, _dynamics, mbs], ids=lambda m: m.__name__)
def test_docstring_examples(module):
    res = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert res.failed == 0


def test_readme_api_tour_runs():
    if not README.exists():
        pytest.skip("README.md not next to the tests")
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), re.S)
    assert blocks
    for code in blocks:
        exec(compile(code, str(README), "exec"), {})


def test_readme_quick_start_commands_are_the_ci_commands():
    text = README.read_text()
    ci = (README.parent / ".ci" / "run").read_text()
    test_cmd = re.search(r"python -m pytest[^`\n]*", text).group(0)
    assert test_cmd in ci
    assert "python -m wheelset report" in text
