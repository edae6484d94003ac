"""Result.to_dict() equals the result JSON of `odocal calibrate --json` on
every bundled dataset, also when the dataset is rebuilt in memory from the
numpy arrays of the loaded one (no files)."""
import json

import pytest

import odocal
from conftest import bundled_datasets, cli_result_json, run_cli
from test_dataset import copy_dataset


@pytest.mark.parametrize("dataset_dir", bundled_datasets(), ids=lambda p: p.name)
def test_to_dict_equals_the_cli_json(dataset_dir, tmp_path):
    cli_text = cli_result_json(dataset_dir, tmp_path)
    loaded = odocal.load_dataset(dataset_dir)
    result = odocal.calibrate(loaded)
    assert result.to_dict() == json.loads(cli_text)
    # Byte for byte, too: the CLI writes ResultToJson and a newline.
    assert result.to_json() + "\n" == cli_text
    in_memory = odocal.calibrate(copy_dataset(loaded))
    assert in_memory.to_dict() == json.loads(cli_text)


def test_refinement_keywords_mean_what_the_cli_flags_mean(tmp_path):
    dataset_dir = bundled_datasets()[1]  # sim-noisy-2m
    cli = json.loads(cli_result_json(
        dataset_dir, tmp_path, "--methods=umbmark,refined", "--loss=huber",
        "--start=given", "--e_b_max=1.05", "--max_iterations=50"))
    result = odocal.calibrate(odocal.load_dataset(dataset_dir), ["umbmark", "refined"],
                              loss="huber", start="given", e_b_max=1.05,
                              max_iterations=50)
    assert result.to_dict() == cli


# The same (name, value) pairs for both front ends: the CLI flag --name=value
# and the keyword name=value both go through the library's one setter
# (refinement_options.h), so each pair gives the same result, or the same
# error (the CLI's after "--").
REFINEMENT_PAIRS = [
    ("segment_distance_m", 0),   # 0: one segment per run, in both.
    ("segment_turn_rad", 0),     # 0: no limit.
    ("loss_scale_m", 0.02),
    ("e_b_max", 1.2),
    ("max_iterations", 30),
    ("start", "given"),
]
BAD_REFINEMENT_PAIRS = [
    ("segment_distance_m", -1),
    ("segment_turn_rad", -0.5),
    ("loss_scale_m", float("nan")),
    ("e_b_min", 1.3),            # Above e_b_max: IsValid names it.
    ("e_d_min", -0.9),
    ("max_iterations", 0),
    ("loss", "l2"),
    ("start", "best"),
]


def cli_flag(name, value):
    text = value if isinstance(value, str) else repr(value)
    return f"--{name}={text}"


@pytest.mark.parametrize("name, value", REFINEMENT_PAIRS)
def test_a_refinement_pair_gives_the_same_result_in_both(name, value,
                                                         tmp_path):
    dataset_dir = bundled_datasets()[1]  # sim-noisy-2m
    cli = json.loads(cli_result_json(dataset_dir, tmp_path,
                                     "--methods=refined", "--loss=huber",
                                     cli_flag(name, value)))
    result = odocal.calibrate(odocal.load_dataset(dataset_dir), ["refined"],
                              loss="huber", **{name: value})
    assert result.to_dict() == cli


@pytest.mark.parametrize("name, value", BAD_REFINEMENT_PAIRS)
def test_a_bad_refinement_pair_gives_the_same_error_in_both(name, value):
    dataset_dir = bundled_datasets()[1]
    with pytest.raises(odocal.UsageError) as caught:
        odocal.calibrate(odocal.load_dataset(dataset_dir), ["refined"],
                         **{name: value})
    code, _, err = run_cli("calibrate", dataset_dir, "--methods=refined",
                           cli_flag(name, value))
    assert code == 2
    assert f"--{caught.value}" in err, (str(caught.value), err)
