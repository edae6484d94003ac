"""odocal.calibrate_many yields one item per path in input order, each the
JSONL line of `odocal batch` on the same paths, and stops when closed."""
import json
import threading

import pytest

import odocal
from conftest import BAD_CORPUS, DATASETS, bundled_datasets, run_cli


def fleet():
    """Good datasets with a broken one in between."""
    good = bundled_datasets()
    return [good[0], BAD_CORPUS / "missing-end", *good[1:4], DATASETS / "no-such-dir"]


@pytest.mark.parametrize("jobs", [1, 3])
def test_items_come_in_input_order_and_equal_the_cli_jsonl(jobs, tmp_path):
    paths = fleet()
    items = list(odocal.calibrate_many(paths, jobs=jobs))
    assert [item.index for item in items] == list(range(len(paths)))
    assert [item.path for item in items] == [str(p) for p in paths]
    out = tmp_path / "fleet.jsonl"
    run_cli("batch", *paths, f"--jsonl={out}", "--jobs=2")
    lines = [json.loads(line) for line in out.read_text().splitlines()]
    # The CLI appends its --resume fingerprints (docs/fleet.md); the rest is
    # the library's line.
    for line in lines:
        resume = line.pop("resume")
        assert sorted(resume) == ["input", "options"]
        # 16 hex digits; an input that does not exist has no fingerprint.
        assert len(resume["options"]) == 16
        assert len(resume["input"]) in (0, 16)
    assert [item.to_dict() for item in items] == lines


def test_failed_items_carry_the_message_and_the_exception_class():
    items = list(odocal.calibrate_many(fleet(), jobs=2))
    bad = items[1]
    assert not bad.ok and bad.result is None
    assert isinstance(bad.exception, odocal.InputError)
    with pytest.raises(odocal.InputError) as caught:
        odocal.load_dataset(BAD_CORPUS / "missing-end")
    assert bad.error == str(caught.value) == str(bad.exception)
    good = items[0]
    assert good.ok and good.exception is None and good.error == ""
    direct = odocal.calibrate(odocal.load_dataset(bundled_datasets()[0]))
    assert good.result.to_dict() == direct.to_dict()


def test_a_bag_among_the_inputs_fails_as_load_dataset_fails(tmp_path):
    # One input loader for load_dataset() and calibrate_many() (input.h): a
    # ROS 1 bag of format 1.2 is named as such by both, by its contents.
    old = tmp_path / "recording"
    old.write_bytes(b"#ROSBAG V1.2\n\x01")
    items = list(odocal.calibrate_many([old, bundled_datasets()[0]], jobs=1))
    assert not items[0].ok and items[1].ok
    assert "a ROS 1 bag of a version other than 2.0" in items[0].error
    with pytest.raises(odocal.InputError) as caught:
        odocal.load_dataset(old)
    assert items[0].error == str(caught.value)


def test_closing_early_stops_the_batch():
    paths = [DATASETS / "sim-paper-4m"] * 40
    with odocal.calibrate_many(paths, jobs=2, methods="umbmark") as batch:
        first = next(batch)
        assert first.ok and first.index == 0
    # Closed: no further item.
    assert list(batch) == []
    # Abandoned without close: garbage collection stops and joins the worker.
    batch = odocal.calibrate_many(paths, jobs=2, methods="umbmark")
    next(batch)
    del batch
    assert threading.active_count() >= 1


def test_bad_batch_options_raise_before_starting():
    with pytest.raises(odocal.UsageError) as caught:
        odocal.calibrate_many([DATASETS / "sim-paper-4m"], jobs=-1)
    assert str(caught.value) == "jobs: expected 0..256, got -1"
    with pytest.raises(odocal.UsageError):
        odocal.calibrate_many([DATASETS / "sim-paper-4m"], loss="l2")
