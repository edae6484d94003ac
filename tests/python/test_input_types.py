"""Arrays and dicts of the wrong type are odocal.InputError naming the field,
never silently converted (a complex array losing its imaginary part, a
datetime64 array becoming its raw ticks) nor pybind11's bare RuntimeError
(issue 30)."""
import numpy as np
import pytest

import odocal
from conftest import DATASETS


def sim_run():
    """A run of the bundled simulation, with its arrays."""
    return odocal.load_dataset(DATASETS / "sim-paper-4m").runs[0]


def run_with(**arrays):
    base = sim_run()
    fields = dict(t_s=base.t_s, left_ticks=base.left_ticks,
                  right_ticks=base.right_ticks, end=base.end)
    fields.update(arrays)
    return odocal.Run(base.id, base.direction, **fields)


@pytest.mark.parametrize("field", ["t_s", "left_ticks", "right_ticks"])
@pytest.mark.parametrize("make", [
    lambda a: a.astype(np.complex128),
    lambda a: a.astype(np.int64).astype("datetime64[ns]"),
    lambda a: a.astype(np.int64).astype("timedelta64[ns]"),
    lambda a: a.astype(bool),
    lambda a: a.astype(str),
], ids=["complex", "datetime64", "timedelta64", "bool", "str"])
def test_non_real_arrays_are_refused(field, make):
    values = make(np.asarray(getattr(sim_run(), field)))
    with pytest.raises(odocal.InputError) as caught:
        run_with(**{field: values})
    assert field in str(caught.value)
    assert "expected real numbers, got an array of dtype" in str(caught.value)


def test_real_arrays_of_any_width_are_taken():
    base = sim_run()
    run = run_with(left_ticks=np.asarray(base.left_ticks).astype(np.int32),
                   right_ticks=list(np.asarray(base.right_ticks)),
                   t_s=np.asarray(base.t_s).astype(np.float32).astype(
                       np.float64))
    assert list(run.left_ticks) == list(base.left_ticks)


def test_a_complex_ground_truth_is_refused():
    base = sim_run()
    truth = np.zeros((3, 4), dtype=np.complex128)
    truth[:, 0] = [0.0, 1.0, 2.0]
    with pytest.raises(odocal.InputError) as caught:
        odocal.Run("t", t_s=base.t_s, left_ticks=base.left_ticks,
                   right_ticks=base.right_ticks, ground_truth=truth)
    assert "ground_truth" in str(caught.value)


@pytest.mark.parametrize("truth, message", [
    ({"E_b": "0.99"}, "truth: E_b: expected a number, got str"),
    ({"E_d": None}, "truth: E_d: expected a number, got NoneType"),
    ({"E_s": [1.0]}, "truth: E_s: expected a number, got list"),
    ({"E_b": True}, "truth: E_b: expected a number, got bool"),
    ({"E_b": 1 + 2j}, "truth: E_b: expected a number, got complex"),
    ({"E_b": float("nan")}, "truth: E_b: expected a positive finite number"),
    ({"E_b": -1.0}, "truth: E_b: expected a positive finite number"),
    ({"diameter_model": 3}, "truth: diameter_model: expected avg, left or"),
    ({1: 0.99}, "truth: keys must be str"),
    ([("E_b", 0.99)], "truth: expected a dict"),
    ("E_b=0.99", "truth: expected a dict"),
])
def test_a_wrong_type_in_truth_is_an_input_error(truth, message):
    loaded = odocal.load_dataset(DATASETS / "sim-paper-4m")
    with pytest.raises(odocal.InputError) as caught:
        odocal.Dataset(loaded.robot, loaded.runs, name="t",
                       side_m=loaded.side_m, truth=truth)
    assert message in str(caught.value)


def test_numpy_numbers_are_truth_values():
    loaded = odocal.load_dataset(DATASETS / "sim-paper-4m")
    dataset = odocal.Dataset(loaded.robot, loaded.runs, name="t",
                             side_m=loaded.side_m,
                             truth={"E_b": np.float32(0.5), "E_d": np.int64(1)})
    assert dataset.truth["E_b"] == 0.5 and dataset.truth["E_d"] == 1.0
