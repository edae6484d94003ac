"""The type stub python/odocal/__init__.pyi against the module: every
public name and every public member of each class is in both, and
calibrate()'s refinement keywords are the library's (refinement_defaults)."""
import ast
import os
import pathlib

import odocal
from conftest import DATASETS

STUB = pathlib.Path(os.environ.get("ODOCAL_SOURCE_DIR", ".")) / "python" / \
    "odocal" / "__init__.pyi"


def stub_tree():
    return ast.parse(STUB.read_text())


def test_the_stub_names_exactly_the_public_api():
    names = {node.name for node in stub_tree().body
             if isinstance(node, (ast.FunctionDef, ast.ClassDef))}
    assert names == set(odocal.__all__)


def test_each_class_has_the_members_the_stub_gives():
    for node in stub_tree().body:
        if not isinstance(node, ast.ClassDef):
            continue
        stubbed = {item.name for item in node.body
                   if isinstance(item, ast.FunctionDef)}
        stubbed |= {item.target.id for item in node.body
                    if isinstance(item, ast.AnnAssign)}
        stubbed = {name for name in stubbed if not name.startswith("_")}
        runtime = {name for name in dir(getattr(odocal, node.name))
                   if not name.startswith("_")}
        if issubclass(getattr(odocal, node.name), BaseException):
            continue  # Their members (EstimationError.result) are per instance.
        assert stubbed == runtime, node.name


def test_refinement_defaults_come_from_the_library():
    defaults = odocal.refinement_defaults()
    assert defaults["loss"] == "none" and defaults["start"] == "global"
    assert defaults["e_b_min"] == 0.8 and defaults["e_b_max"] == 1.25
    assert defaults["segment_distance_m"] == 0  # Unlimited.
    assert defaults["estimate_sensor_mount"] is True
    # Passing every default changes nothing.
    dataset = odocal.load_dataset(DATASETS / "sim-paper-4m")
    assert (odocal.calibrate(dataset, ["refined"], **defaults).to_dict() ==
            odocal.calibrate(dataset, ["refined"]).to_dict())
