"""Result.to_dict() equals the result JSON of `odocal calibrate --json` on
every bundled dataset, also when the dataset is rebuilt in memory from the
numpy arrays of the loaded one (no files)."""
import json

import pytest

import odocal
from conftest import bundled_datasets, cli_result_json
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
