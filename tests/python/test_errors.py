"""Errors are odocal.Error subclasses carrying the CLI's one-line message:
every dataset of the bad-input corpus (tests/data/bad) raises InputError
with what `odocal calibrate` prints (exit 3); estimation failures raise
EstimationError as the CLI exits 4; bad options UsageError as it exits 2."""
import pytest

import odocal
from conftest import BAD_CORPUS, DATASETS, run_cli

BAD_DATASETS = sorted(p for p in BAD_CORPUS.iterdir() if p.is_dir())


def cli_error(*args, starts="odocal: "):
    """The CLI's exit code and its first error line that begins with
    'starts' ("odocal: " by default), without the "odocal: "."""
    code, out, err = run_cli(*args)
    lines = [line for line in err.splitlines() if line.startswith(starts)]
    assert lines, err
    return code, lines[0][len("odocal: "):], out


def test_the_corpus_is_there():
    assert len(BAD_DATASETS) >= 30


@pytest.mark.parametrize("bad_dir", BAD_DATASETS, ids=lambda p: p.name)
def test_bad_dataset_raises_input_error_with_the_cli_message(bad_dir):
    with pytest.raises(odocal.InputError) as caught:
        odocal.load_dataset(bad_dir)
    message = str(caught.value)
    assert "\n" not in message and message
    for part in (bad_dir / "expected_error").read_text().splitlines():
        if part:
            assert part in message
    code, cli_message, out = cli_error("calibrate", bad_dir)
    assert code == 3 and out == ""
    assert message == cli_message


def test_a_missing_directory_is_an_input_error():
    with pytest.raises(odocal.InputError):
        odocal.load_dataset(DATASETS / "no-such-dataset")


def test_estimation_failure_raises_estimation_error_like_exit_4(tmp_path):
    loaded = odocal.load_dataset(DATASETS / "sim-paper-4m")
    only_cw = odocal.Dataset(
        loaded.robot,
        [odocal.Run(r.id, r.direction, t_s=r.t_s, left_ticks=r.left_ticks,
                    right_ticks=r.right_ticks, end=r.end)
         for r in loaded.runs if r.direction == "cw"],
        name="only-cw", side_m=loaded.side_m)
    only_cw.write(str(tmp_path / "only-cw"))
    with pytest.raises(odocal.EstimationError) as caught:
        odocal.calibrate(only_cw, ["umbmark"])
    assert str(caught.value).startswith("estimation failed: ")
    code, cli_message, _ = cli_error("calibrate", tmp_path / "only-cw",
                                     "--methods=umbmark",
                                     starts="odocal: estimation failed: ")
    assert code == 4
    assert str(caught.value) == cli_message
    assert caught.value.result is None or isinstance(caught.value.result, odocal.Result)


@pytest.mark.parametrize("kwargs, flag", [
    (dict(methods="umbmark,nope"), "--methods=umbmark,nope"),
    (dict(methods="umbmark,umbmark"), "--methods=umbmark,umbmark"),
    (dict(loss="l2"), "--loss=l2"),
])
def test_usage_errors_carry_the_cli_message_without_the_dashes(kwargs, flag):
    with pytest.raises(odocal.UsageError) as caught:
        odocal.calibrate(odocal.load_dataset(DATASETS / "sim-paper-4m"), **kwargs)
    code, cli_message, _ = cli_error("calibrate", DATASETS / "sim-paper-4m", flag)
    assert code == 2
    assert "--" + str(caught.value) == cli_message


def test_the_exception_classes_form_one_hierarchy():
    for cls in (odocal.UsageError, odocal.InputError, odocal.EstimationError):
        assert issubclass(cls, odocal.Error) and cls.__module__ == "odocal"
    assert issubclass(odocal.Error, Exception)
