"""odocal.calibrate on datasets with known errors: the estimates, the numpy
covariance, the options, and the Result's views."""
import json

import numpy as np
import pytest

import odocal
from conftest import DATASETS

# Noise-free squares: the refinement has no model bias, so it recovers the
# truth to solver precision (1e-9, as tests/refine/refinement_test.cc); the
# closed forms carry the second-order bias ~(alpha + beta)^2, below 2e-3 at
# L = 1 m (CONVENTIONS §8, tests/fleet/calibrate_test.cc).
kRefinedTolerance = 1e-9
kSecondOrderBias = 2e-3


@pytest.fixture(scope="module")
def noiseless():
    dataset = odocal.simulate(e_b=1.01, e_d=1.005, side_m=1.0,
                              runs_per_direction=2, seed=3)
    return odocal.calibrate(dataset)


def test_recovers_known_errors_from_noiseless_squares(noiseless):
    assert noiseless.methods == odocal.known_methods()
    assert noiseless.usable and noiseless.reason == ""
    refined = noiseless["refined"]
    assert refined.e_b == pytest.approx(1.01, abs=kRefinedTolerance)
    assert refined.e_d == pytest.approx(1.005, abs=kRefinedTolerance)
    assert refined.e_s is None  # A square cannot observe the wheel scale.
    for estimate in noiseless.estimates:
        assert estimate.usable, estimate.reason
        assert estimate.e_d == pytest.approx(1.005, abs=kSecondOrderBias)
        # b = E_b b_n (methods.h).
        assert estimate.corrected.wheelbase_m == pytest.approx(estimate.e_b * 0.385, rel=1e-15)
    assert noiseless["umbmark"].covariance is None
    assert noiseless["umbmark"].e_b_std is None
    assert "refined" in noiseless and "nope" not in noiseless
    with pytest.raises(KeyError):
        noiseless["nope"]


def test_covariance_is_a_numpy_array_matching_the_json_and_the_stds():
    result = odocal.calibrate(odocal.load_dataset(DATASETS / "sim-noisy-2m"),
                              methods="refined")
    refined = result["refined"]
    cov = refined.covariance
    assert isinstance(cov, np.ndarray) and cov.shape == (2, 2)
    np.testing.assert_array_equal(cov, cov.T)
    assert np.all(np.linalg.eigvalsh(cov) > 0)
    assert refined.e_b_std == pytest.approx(np.sqrt(cov[0, 0]), rel=1e-12)
    assert refined.e_d_std == pytest.approx(np.sqrt(cov[1, 1]), rel=1e-12)
    as_json = result.to_dict()["estimates"]["refined"]
    np.testing.assert_array_equal(cov, np.array(as_json["covariance"]))
    assert as_json["E_b"] == refined.e_b


def test_methods_as_a_list_or_a_comma_separated_string():
    dataset = odocal.load_dataset(DATASETS / "sim-paper-4m")
    a = odocal.calibrate(dataset, ["coupled", "umbmark"])
    b = odocal.calibrate(dataset, "coupled,umbmark")
    assert a.methods == b.methods == ["coupled", "umbmark"]
    assert a.to_dict() == b.to_dict()


def test_refinement_options_reach_the_solver():
    dataset = odocal.load_dataset(DATASETS / "sim-noisy-2m")  # truth E_b = 1.01
    free = odocal.calibrate(dataset, ["refined"])
    assert free["refined"].e_b > 1.0
    # A box that excludes the optimum: the library refuses an estimate on
    # the bound (refine), so the option did reach the solver.
    with pytest.raises(odocal.EstimationError) as caught:
        odocal.calibrate(dataset, ["refined"], e_b_max=1.0, start="given")
    assert "bound E_b = 1" in str(caught.value)
    assert not caught.value.result["refined"].usable
    # Its parameter file is refused as the CLI refuses it, not "" (exit 4).
    with pytest.raises(odocal.EstimationError) as ros:
        caught.value.result.ros_params("refined")
    assert "refined is not usable" in str(ros.value)


def test_estimate_sensor_mount_reaches_the_solver():
    # The free recording's windows determine its mount (estimated by
    # default); estimate_sensor_mount=False holds it at the identity.
    dataset = odocal.load_dataset(DATASETS / "optiodom" / "free" /
                                  "020120212354")
    refined = odocal.calibrate(dataset, ["refined"])
    as_json = refined.to_dict()["estimates"]["refined"]
    assert {"x_m", "y_m", "yaw_rad", "yaw_rad_std"} <= set(
        as_json["sensor_mount"])
    held = odocal.calibrate(dataset, ["refined"],
                            estimate_sensor_mount=False).to_dict()
    assert held["estimates"]["refined"]["sensor_mount"] is None
    assert "not estimated" in held["estimates"]["refined"][
        "sensor_mount_reason"]


def test_result_views_match_the_library_outputs(noiseless):
    as_dict = noiseless.to_dict()
    assert as_dict["format"] == "odocal-result/1"
    assert json.loads(noiseless.to_json()) == as_dict
    assert json.loads(noiseless.to_json(indent=-1)) == as_dict
    assert "\n" not in noiseless.to_json(indent=-1)
    assert noiseless.ros_method == "refined"
    assert "wheel_separation_multiplier" in noiseless.ros_params()
    assert "umbmark" in noiseless.table()
    assert noiseless.e_max_syst_before_m > noiseless["refined"].e_max_syst_after_m
    with pytest.raises(odocal.UsageError):
        noiseless.ros_params("nope")


@pytest.mark.parametrize("kwargs, message", [
    (dict(methods="nope"), "methods: "),
    (dict(methods=["umbmark", "umbmark"]), "methods: "),
    (dict(loss="l2"), 'loss: expected none, huber or cauchy, got "l2"'),
    (dict(start="best"), 'start: expected global or given, got "best"'),
    (dict(max_iterations="many"), "max_iterations: expected an int"),
    (dict(segment_turn_rad=-1.0), "segment_turn_rad: must be >= 0 (0: no limit)"),
    (dict(e_b_min=1.3), "e_b_min: must be finite, > 0 and below e_b_max"),
    (dict(tolerance=1.0), 'unknown option "tolerance"'),
    (dict(ros_method="nope"), "ros_method: "),
])
def test_bad_options_raise_usage_error(kwargs, message):
    dataset = odocal.load_dataset(DATASETS / "sim-paper-4m")
    with pytest.raises(odocal.UsageError) as caught:
        odocal.calibrate(dataset, **kwargs)
    assert str(caught.value).startswith(message)
    assert "\n" not in str(caught.value)
