"""pytest options and fixtures of the command-line tool tests: the binaries under test and a work
folder per test. ctest passes the options (tests/tools/CMakeLists.txt), one ctest entry per test."""
import os

import pytest


def pytest_addoption(parser):
    parser.addoption("--localize", help="the ilm-localize binary")
    parser.addoption("--generate", help="the ilm-make-sample-log binary")
    parser.addoption("--source", help="the repository (for config/ and tests/data/)")
    parser.addoption("--experiments", help="the ilm-experiments binary")
    parser.addoption("--work", help="a folder for the files a test writes (default: pytest's tmp_path)")
    parser.addoption("--existing", help="check this ilm-experiments output folder instead of running --quick")


def _option(request, name):
    value = request.config.getoption(name)
    if not value:
        pytest.fail(f"--{name} is required (ctest passes it: tests/tools/CMakeLists.txt)")
    return os.path.abspath(value)


@pytest.fixture
def work(request, tmp_path):
    """The test's work folder: --work when given (ctest keeps it in the build tree), else tmp_path."""
    folder = request.config.getoption("work")
    if not folder:
        return str(tmp_path)
    os.makedirs(folder, exist_ok=True)
    return folder


@pytest.fixture
def localize(request):
    return _option(request, "localize")


@pytest.fixture
def generate(request):
    return _option(request, "generate")


@pytest.fixture
def source(request):
    return _option(request, "source")


@pytest.fixture
def experiments(request):
    return _option(request, "experiments")


@pytest.fixture
def existing(request):
    return request.config.getoption("existing")
