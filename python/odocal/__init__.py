"""odocal: calibration of the systematic odometry errors of differential-drive robots.

The Python face of the odocal C++ library (docs/python.md). Units are SI (m,
rad, s); poses are in each run's frame (x forward, y left, yaw CCW positive);
E_b = b_actual / b_n, E_d = D_R / D_L, E_s = D_a,actual / D_a,n.

    import odocal
    dataset = odocal.load_dataset("datasets/sim-noisy-2m")
    result = odocal.calibrate(dataset, methods=["umbmark", "refined"])
    result["refined"].e_b, result["refined"].covariance
    result.to_dict()          # the JSON of `odocal calibrate --json`

Errors are raised as odocal.Error subclasses with the CLI's one-line
message: UsageError (an argument out of range; the CLI's exit 2),
InputError (an unreadable or invalid dataset; exit 3) and EstimationError
(no usable estimate; exit 4). Loading, calibrating, simulating and batches
release the GIL, so several Python threads calibrate in parallel.
"""

from odocal._odocal import (
    BatchItem,
    BatchIterator,
    Dataset,
    DesignResult,
    Error,
    Estimate,
    EstimationError,
    InputError,
    Result,
    Robot,
    Run,
    UsageError,
    __version__,
    known_methods,
    paper_robot,
    refinement_defaults,
)
from odocal import _odocal

__all__ = [
    "BatchItem", "BatchIterator", "Dataset", "DesignResult", "Error",
    "Estimate", "EstimationError", "InputError", "Result", "Robot", "Run",
    "UsageError", "calibrate", "calibrate_many", "design_track",
    "import_bag", "known_methods", "load_dataset", "paper_robot",
    "refinement_defaults", "simulate",
]


def load_dataset(path):
    """Loads a dataset directory: an odocal dataset (dataset.yaml) or an OptiOdom
    recording, detected automatically; ``path`` may also name the dataset.yaml
    or the metadata file. Raises InputError naming the file, line or key."""
    return _odocal.load_dataset(path)


def import_bag(paths, config):
    """Reads ROS recordings with an import config like ``odocal import`` and
    returns the Dataset (docs/ros.md).

    ``paths``: one bag (an MCAP file, a rosbag2 directory or .db3, a ROS 1
    .bag), a list of bags (several recordings of one drive, merged by time),
    or None for the bags the config lists (``bags: [...]``). ``config``: the
    import config (YAML). Raises InputError with the CLI's one-line message.
    """
    return _odocal.import_bag(paths, config)


def calibrate(dataset, methods=None, *, ros_method="", **refinement_options):
    """Calibrates ``dataset`` like ``odocal calibrate``; returns a Result.

    ``methods``: None (every method the dataset supports), a list of names or
    a comma-separated str (odocal.known_methods()). ``ros_method``: the
    method Result.ros_params() defaults to. ``refinement_options`` configure
    the "refined" method, with the CLI's flag names: loss ("none", "huber",
    "cauchy"), loss_scale_m, max_iterations, start ("global", "given"),
    e_b_min, e_b_max, e_d_min, e_d_max, e_s_min, e_s_max, segment_distance_m
    (0: one segment per run), segment_turn_rad (0: no limit),
    estimate_sensor_mount (bool), max_clock_offset_s (0: held at 0); parsed
    by the library's one setter, as the flags are, from the defaults
    refinement_defaults() lists. Raises
    UsageError for a bad option and EstimationError ("estimation failed:
    ...", with the partial result as ``.result``) when a method gives no usable estimate, where the CLI exits 4.
    """
    return _odocal.calibrate(dataset, methods, ros_method=ros_method,
                             **refinement_options)


def simulate(*, robot=None, e_b=1.0, e_d=1.0, e_s=1.0, diameter_model="avg",
             side_m=4.0, runs_per_direction=5, speed_mps=0.2, dt_s=0.1,
             slip_std=0.0, endpoint_std_m=0.0, yaw_std_rad=None, seed=1,
             name="simulated"):
    """Simulates UMBmark squares like ``odocal simulate`` and returns the Dataset.

    ``robot`` is the nominal Robot (None: paper_robot(), the seed paper's
    robot, by name); e_b, e_d, e_s the
    true errors, split between the wheels by ``diameter_model`` ("avg",
    "left", "right"); ``slip_std`` the per-sample multiplicative wheel slip;
    ``endpoint_std_m`` the per-axis noise of the measured end; ``yaw_std_rad``
    the end-yaw noise (None: yaw not measured). Raises UsageError.
    """
    return _odocal.simulate(
        robot=paper_robot() if robot is None else robot, e_b=e_b, e_d=e_d, e_s=e_s, diameter_model=diameter_model,
        side_m=side_m, runs_per_direction=runs_per_direction,
        speed_mps=speed_mps, dt_s=dt_s, slip_std=slip_std,
        endpoint_std_m=endpoint_std_m, yaw_std_rad=yaw_std_rad, seed=seed,
        name=name)


def design_track(*, robot=None, speed_mps=0.2, dt_s=0.1,
                 sides_m=(0.5, 1.0, 2.0, 3.0, 4.0), runs_per_direction=5,
                 e_b=0.96, e_d=0.98, diameter_model="avg", noise="paper",
                 slip_std=0.0, trials=400, seed=1, methods=None,
                 validation_side_m=4.0, jobs=1):
    """Runs the track study of ``odocal design-track``; returns a DesignResult.

    ``robot``: the nominal Robot (None: paper_robot()).
    ``noise``: "paper" (Table 1), "linear:STD_PER_M" or "table:FILE".
    The result does not depend on ``jobs``. Raises UsageError for bad
    options, InputError for an unreadable noise table, EstimationError
    ("design-track: ...") when a Cramer-Rao bound cannot be computed.
    """
    return _odocal.design_track(
        robot=paper_robot() if robot is None else robot, speed_mps=speed_mps, dt_s=dt_s, sides_m=list(sides_m),
        runs_per_direction=runs_per_direction, e_b=e_b, e_d=e_d,
        diameter_model=diameter_model, noise=noise, slip_std=slip_std,
        trials=trials, seed=seed, methods=methods,
        validation_side_m=validation_side_m, jobs=jobs)


def calibrate_many(paths, *, jobs=1, window=0, methods=None, ros_method="",
                   **refinement_options):
    """Calibrates every dataset of ``paths`` like ``odocal batch``.

    Returns a BatchIterator that yields one BatchItem per path, in input
    order, while ``jobs`` threads (0: one per hardware thread) work ahead by
    at most ``window`` items (0: 2 x jobs). A dataset that fails gives an
    item with ok False and the CLI's message in ``error``; the others go on.
    Options as calibrate(); raises UsageError before starting on bad ones.
    """
    return _odocal.calibrate_many(paths, jobs=jobs, window=window,
                                  methods=methods, ros_method=ros_method,
                                  **refinement_options)
