"""Euler–Bernoulli against Timoshenko on the validation side: model names with -eb, the
attribution's beam-theory step, the check command's expected shift."""

import pytest

from carriage.parameters import paper_vehicle
from validation.registry import FULL, PAPER, modal, parse, parse_list


@pytest.mark.parametrize("name, spec", [("full-eb", FULL.euler_bernoulli()), ("paper-eb", PAPER.euler_bernoulli()),
                                        ("modal-20-eb", modal(20).euler_bernoulli()), ("modal-020-eb", modal(20).euler_bernoulli())])
def test_eb_names(name, spec):
    assert parse(name) == spec and spec.beam == "euler-bernoulli"
    assert parse(spec.name) == spec


@pytest.mark.parametrize("bad", ["-eb", "full-eb-eb", "fem-eb", "modal-0-eb"])
def test_bad_eb_names_are_refused(bad):
    with pytest.raises(ValueError, match="is not a model"):
        parse(bad)


def test_a_model_with_and_without_eb_is_two_models():
    assert parse_list("full,full-eb") == ("full", "full-eb")
    with pytest.raises(ValueError, match="twice"):
        parse_list("full-eb,full-eb")


def test_eb_of_a_vehicle_without_shear_is_the_vehicle():
    v = paper_vehicle()
    assert FULL.euler_bernoulli().vehicle(v) == FULL.vehicle(v)
