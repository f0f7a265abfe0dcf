"""CI detection (tests/conftest.py): only the usual true values make engine tests fail."""
import pytest

from tests.conftest import in_ci


@pytest.mark.parametrize("value", ["1", "true", "TRUE", "True", "yes", "Yes", "on", "ON", " 1 "])
def test_true_values_are_ci(value):
    assert in_ci({"CI": value})


@pytest.mark.parametrize("value", ["0", "false", "False", "no", "off", "", "2", "ci"])
def test_other_values_are_not_ci(value):
    assert not in_ci({"CI": value})


def test_unset_is_not_ci():
    assert not in_ci({})
