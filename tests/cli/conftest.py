import pytest


@pytest.fixture
def library(tmp_path):
    return tmp_path / "lib"
