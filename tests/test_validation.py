"""Every parameter class refuses hostile values with a ValueError naming the class and the field."""

import dataclasses
import math
import re

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from medaextra import validation as V
from medaextra.analysis.footfalls import FootfallParams
from medaextra.body.insect import Measurement
from medaextra.body.masses import THESIS_SCENE_MASSES
from medaextra.body.robot import BodySegment, RobotGeometry
from medaextra.control.controller import ControllerParams
from medaextra.control.cpg import CPGParams
from medaextra.control.feedback import FeedbackParams, ForceParams, GateParams
from medaextra.control.forward_model import ForwardModelParams
from medaextra.control.learning import DualRateParams
from medaextra.control.rbf import RBFParams
from medaextra.data.steps import StepParams
from medaextra.data.synthetic import DEFAULT_STEPS
from medaextra.data.tracks import Calibration, CleaningParams
from medaextra.experiments.mi_sweep import SweepParams
from medaextra.experiments.selforg import Cell
from medaextra.experiments.walk import Perturbation
from medaextra.sim.physics import Actuation, SimParams
from medaextra.sim.terrain import Plane, Rough, Slope

INSTANCES = {
    "CPGParams": CPGParams(), "RBFParams": RBFParams(), "ForwardModelParams": ForwardModelParams(),
    "DualRateParams": DualRateParams(), "ControllerParams": ControllerParams(), "Actuation": Actuation(),
    "SimParams": SimParams(), "SweepParams": SweepParams(), "Cell": Cell(),
    "Perturbation": Perturbation(kind="knock", leg="LF", at_s=10.0), "FootfallParams": FootfallParams(),
    "RobotGeometry": RobotGeometry(), "BodySegment": BodySegment(name="abdomen", length_m=0.24, centre_x_m=0.0),
    "MassModel": THESIS_SCENE_MASSES, "Measurement": Measurement(mean=7.1, sd=0.5, unit="mm"),
    "CleaningParams": CleaningParams(), "Calibration": Calibration(), "StepParams": StepParams(),
    "SyntheticStep": DEFAULT_STEPS[0], "Plane": Plane(), "Slope": Slope(), "Rough": Rough(),
    "ForceParams": ForceParams(), "FeedbackParams": FeedbackParams(), "GateParams": GateParams(),
}
FIELDS = [(cls, f.name) for cls, inst in INSTANCES.items() for f in dataclasses.fields(inst)]

ACCEPTS_NONE = {("ControllerParams", "swing_s"), ("Cell", "alpha"), ("Cell", "mi"),
                ("SweepParams", "replace_centers"), ("Calibration", "lateral_to_dorsal")}
FREE_TEXT = {("MassModel", "name"), ("MassModel", "source"), ("BodySegment", "name")}

HOSTILE = [float("nan"), float("inf"), -float("inf"), None, "abc", [], {}, object(), (1.0, float("nan"))]


def build(cls: str, field: str, value):
    return dataclasses.replace(INSTANCES[cls], **{field: value})


def names_field(err: ValueError, cls: str, field: str) -> bool:
    text = str(err)
    return cls in text and field in text


def test_fields_are_covered():
    assert len(INSTANCES) == 25 and len(FIELDS) >= 150  # every field of every parameter class is probed


@pytest.mark.parametrize("cls,field", FIELDS, ids=[f"{c}.{f}" for c, f in FIELDS])
def test_defaults_are_valid_and_hostile_values_are_refused(cls, field):
    original = getattr(INSTANCES[cls], field)
    assert build(cls, field, original) == INSTANCES[cls]
    for value in HOSTILE:
        if value is None and (cls, field) in ACCEPTS_NONE:
            continue
        if isinstance(value, str) and (cls, field) in FREE_TEXT:
            continue
        with pytest.raises(ValueError) as info:
            build(cls, field, value)
        assert names_field(info.value, cls, field), f"{cls}.{field} = {value!r}: {info.value}"


values = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True), st.integers(min_value=-10**12, max_value=10**12),
    st.none(), st.booleans(), st.text(max_size=8), st.lists(st.floats(), max_size=4).map(tuple),
)


@settings(max_examples=1500, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(FIELDS), values)
def test_any_value_is_accepted_or_refused_by_name(cls_field, value):
    """Whatever is thrown at any field: either a valid object or a ValueError naming the field,
    never another exception, and never a non-finite number accepted."""
    cls, field = cls_field
    try:
        obj = build(cls, field, value)
    except ValueError as err:
        assert names_field(err, cls, field), f"{cls}.{field} = {value!r}: {err}"
        return
    stored = getattr(obj, field)
    if isinstance(stored, float):
        assert math.isfinite(stored), f"{cls}.{field} accepted {value!r}"


def test_shared_helpers():
    with pytest.raises(ValueError, match=r"A\.b = True is invalid: must be an integer >= 1"):
        V.check_int("A", "b", True, 1)
    with pytest.raises(ValueError, match=r"A\.b = 'x' is invalid: must be one of 'p', 'q'"):
        V.check_choice("A", "b", "x", ("p", "q"))
    with pytest.raises(ValueError, match="a finite number"):
        V.check_in_range("A", "b", None, 0, 1)
    V.check_in_range("A", "b", 0.5, 0, 1)
    V.check_finite_tuple("A", "b", (1, 2.5), 2)
    with pytest.raises(ValueError, match="finite numbers only"):
        V.check_finite_tuple("A", "b", (1, float("inf")), 2)


def test_regressions_named_in_the_audit():
    with pytest.raises(ValueError, match=r"ForwardModelParams\.epsilon"):
        ForwardModelParams(epsilon=float("nan"))
    with pytest.raises(ValueError, match=r"GateParams\.timeout_s"):
        GateParams(timeout_s=None)
    with pytest.raises(ValueError, match=r"RBFParams\.ridge"):
        RBFParams(ridge=float("nan"))
    with pytest.raises(ValueError, match=r"RobotGeometry\.body"):
        RobotGeometry(body="abc")
    with pytest.raises(ValueError, match=r"SimParams\.gravity_m_s2"):
        SimParams(gravity_m_s2=-9.81)
    step = DEFAULT_STEPS[0]
    end_inside_swing = step.swing_onset + step.swing_frames // 2
    with pytest.raises(ValueError, match="track_dorsal"):  # the interval must contain the whole swing
        dataclasses.replace(step, track_dorsal=(step.track_dorsal[0], end_inside_swing))
    with pytest.raises(ValueError, match=r"Cell\.overrides"):
        Cell(overrides=(("no_such_field", 1.0),))
    with pytest.raises(ValueError, match=r"ControllerParams\.gate"):
        Cell(overrides=(("gate", "sometimes"),))


# ---- every numeric field of the frozen parameter dataclasses has a physical range ----

def _parameter_classes():
    import dataclasses
    import importlib
    import pkgutil

    found = {}
    for package in ("medaextra.control", "medaextra.sim", "medaextra.body", "medaextra.experiments",
                    "medaextra.analysis"):
        for info in pkgutil.iter_modules(importlib.import_module(package).__path__):
            module = importlib.import_module(f"{package}.{info.name}")
            for obj in vars(module).values():
                if (isinstance(obj, type) and dataclasses.is_dataclass(obj) and obj.__module__ == module.__name__
                        and obj.__dataclass_params__.frozen):
                    found[obj.__qualname__] = obj
    return found


def _numeric_fields():
    import dataclasses

    out = []
    for name, cls in sorted(_parameter_classes().items()):
        try:
            base = cls()
        except TypeError:  # no defaults: a result type, not parameters
            continue
        for f in dataclasses.fields(cls):
            value = getattr(base, f.name)
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                out.append(pytest.param(cls, f.name, id=f"{name}.{f.name}"))
    return out


NEGATIVE_IS_MEANINGFUL = {  # -1 is a valid value of these (angles, signed weights and offsets)
    "ControllerParams.hold_angle_deg", "ControllerParams.hold_lead", "CPGParams.w_cross", "CPGParams.bias",
    "RBFParams.initial_weight", "Slope.angle_deg", "CPGParams.mi"}


@pytest.mark.parametrize("cls, name", _numeric_fields())
def test_absurd_values_of_every_numeric_parameter_are_refused_naming_the_field(cls, name):
    import dataclasses

    base = cls()
    bad = [1e300] + ([] if f"{cls.__qualname__}.{name}" in NEGATIVE_IS_MEANINGFUL else [-1])
    for value in bad:
        with pytest.raises(ValueError, match=re.escape(name)):
            dataclasses.replace(base, **{name: value})
