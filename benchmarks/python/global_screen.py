"""The global start of odocal's default refinement, in vectorised numpy.

The twin of `--start=global` (docs/refinement.md, "Global start") for
refine_square.py's numpy_global solver: a grid over the box whose step moves
the predicted heading by at most 1 rad, a cost at every grid point from
merged arcs with a bound on its error, exact costs only where the bounds
cannot decide a local minimum (8-neighbour), and the grid minima as further
starts. Written from the method's description, not from the C++ code: the
arcs are merged over aligned blocks of 64, 32, ..., 2 samples in which both
wheels travel one way or turn against each other one way (the C++ screen
merges greedily), and every pass is a numpy pass over all grid points and
all runs at once.

The avg diameter model (E_s = 1) with the box of refine_square.py.
"""
import math

import numpy as np

# Grid step in heading phase (rad) and the largest grid per axis.
GRID_PHASE_STEP_RAD = 1.0
MAX_GRID_POINTS_PER_AXIS = 128
# Merged arcs: at most 64 samples, and a position error of at most 1 mm at
# the nominal robot (the bound scales with the point's wheel scales).
MAX_ARC_SAMPLES = 64
MAX_ARC_ERROR_M = 1e-3
# Rounding of either pass, relative to a run's cost.
ROUNDING_SLACK = 1e-10


def distinct_increments(left, right):
    """The distinct (left, right) count pairs, ((left, right) arrays), and
    each sample's index into them. Counts are integers: one int64 key per
    pair sorts in 0.20 ms for 8640 samples (0.45 ms as a complex key)."""
    l, r = left.astype(np.int64), right.astype(np.int64)
    span = int(r.max() - r.min()) + 1
    keys, index = np.unique((l - l.min()) * span + (r - r.min()),
                            return_inverse=True)
    return ((keys // span + l.min()).astype(float),
            (keys % span + r.min()).astype(float)), index


class Arcs:
    """Count increments of all runs, one after the other: run i's are
    [starts[i], starts[i + 1]). The mid counts (counts before an arc plus
    half of it) give the mid heading without a scan."""

    def __init__(self, left, right, starts):
        self.left, self.right, self.starts = left, right, starts
        lengths = np.diff(np.append(starts, len(left)))
        self.left_mid, self.right_mid = (
            np.cumsum(c) - np.repeat((np.cumsum(c) - c)[starts], lengths)
            - 0.5 * c for c in (left, right))

    def share_repeats(self):
        """Computes each distinct increment's chord once a point: the turns'
        merged turns and straights repeat within and across runs (the
        jittered 4 m square: 66 distinct of 200)."""
        self._distinct, self._index = distinct_increments(self.left,
                                                          self.right)
        return self

    def end_positions(self, k_left, k_right, b):
        """Exact-arc end positions (P, runs, 2) at P points given by their
        wheel scales k_left, k_right (m/count) and wheelbases b (m)."""
        k_l, k_r, b = (np.atleast_1d(np.asarray(v, float))[:, None]
                       for v in (k_left, k_right, b))
        left, right = getattr(self, "_distinct", (self.left, self.right))
        ds = 0.5 * (k_r * right + k_l * left)
        half = (0.5 / b) * (k_r * right - k_l * left)
        with np.errstate(invalid="ignore", divide="ignore"):
            chord = np.where(half == 0.0, ds, ds * np.sin(half) / half)
        if hasattr(self, "_index"):
            chord = chord[:, self._index]
        phi = (k_r * self.right_mid - k_l * self.left_mid) / b
        x = np.add.reduceat(chord * np.cos(phi), self.starts, axis=1)
        y = np.add.reduceat(chord * np.sin(phi), self.starts, axis=1)
        return np.stack([x, y], axis=2)


def _kind(left, right):
    """+-1: both wheels travel forward / backward; +-2: they turn against
    each other (right forward / backward); 0: no motion."""
    kind = np.zeros(len(left), dtype=np.int8)
    kind[(left >= 0) & (right >= 0) & (left + right > 0)] = 1
    kind[(left <= 0) & (right <= 0) & (left + right < 0)] = -1
    kind[(right > 0) & (left < 0)] = 2
    kind[(right < 0) & (left > 0)] = -2
    return kind


def merge_arcs(arcs, max_factor):
    """Merged arcs of 'arcs' and, per run, the bound factor (counts^2): the
    end position moves by at most factor * k_L k_R / b * max(E_d, 1/E_d).
    With L_j, R_j a block's counts after its sample j and L, R its totals,
    a block of one travel direction departs from its merged arc by at most
    sum_j max(X_{j-1}, X_j) (|l_j| + |r_j|) / (|L| + |R|) in these units,
    X_j = |R_j L - L_j R|, and a block of turns in place one way by at most
    sum_j |l_j R - r_j L| max(M_{j-1}, M_j) / (|L| + |R|), M_j = |L_j - L/2|
    + |R_j - R/2| (docs/refinement.md, "Global start"); blocks are kept when
    that is at most max_factor, else split in two."""
    left, right = arcs.left, arcs.right
    n = len(left)
    index = np.arange(n)
    kind = _kind(left, right)
    stretch = np.zeros(n, dtype=bool)
    stretch[arcs.starts] = True
    stretch[0] = True
    stretch[1:] |= kind[1:] != kind[:-1]
    stretch |= kind == 0
    pos = index - np.maximum.accumulate(np.where(stretch, index, 0))
    # Samples that may merge: not alone in their stretch. Each level works
    # on the samples no kept block covers (whole blocks of the level).
    alone = stretch & np.append(stretch[1:], True)
    active = index[~alone]
    kept_start, kept_factor = [], []
    size = MAX_ARC_SAMPLES
    while size > 1 and active.size:
        l, r = left[active], right[active]
        first = stretch[active] | (pos[active] & (size - 1) == 0)
        start = np.flatnonzero(first)
        block = np.cumsum(first) - 1
        length = np.diff(np.append(start, active.size))
        c_l, c_r = np.cumsum(l), np.cumsum(r)
        total_l = np.add.reduceat(l, start)
        total_r = np.add.reduceat(r, start)
        l_j = c_l - (c_l - l)[start][block]
        r_j = c_r - (c_r - r)[start][block]
        x = np.abs(r_j * total_l[block] - l_j * total_r[block])
        x_before = np.concatenate(([0.0], x[:-1]))
        x_before[start] = 0.0
        weight = np.abs(l) + np.abs(r)
        # Turns: the departure of each sample's ds / dtheta, weighted by the
        # heading's distance from the block's mid heading.
        m = (np.abs(l_j - 0.5 * total_l[block])
             + np.abs(r_j - 0.5 * total_r[block]))
        m_before = np.concatenate(([0.0], m[:-1]))
        m_before[start] = (np.abs(0.5 * total_l) + np.abs(0.5 * total_r))
        turn = np.abs(l * total_r[block] - r * total_l[block]) \
            * np.maximum(m_before, m)
        is_turn = (np.abs(kind[active]) == 2)[start]
        factor = (np.add.reduceat(np.where(is_turn[block], turn,
                                           np.maximum(x_before, x) * weight),
                                  start)
                  / np.add.reduceat(weight, start))
        keep = (length > 1) & (factor <= max_factor)
        kept_start.append(active[start[keep]])
        kept_factor.append(factor[keep])
        active = active[~keep[block]]
        size //= 2
    covered = np.ones(n, dtype=bool)
    covered[active] = False
    covered[alone] = False
    first = np.zeros(n, dtype=bool)
    for s in kept_start:
        first[s] = True
    first |= ~covered  # Samples in no kept block stay arcs of their own.
    start = np.flatnonzero(first)
    factor = np.zeros(n)
    for s, f in zip(kept_start, kept_factor):
        factor[s] = f
    run = np.searchsorted(arcs.starts, start, side="right") - 1
    merged = Arcs(np.add.reduceat(left, start), np.add.reduceat(right, start),
                  np.searchsorted(run, np.arange(len(arcs.starts))))
    merged.share_repeats()
    return merged, np.bincount(run, weights=factor[start],
                               minlength=len(arcs.starts))


def bound_scale(k_l, k_r, b, e_d):
    """k_L k_R / b max(E_d, 1/E_d) (m/count^2) at points with these wheel
    scales: the parameter part of merge_arcs' bound (odocal's
    ScreenBoundScale)."""
    return k_l * k_r / b * np.maximum(e_d, 1.0 / e_d)


def near_any(minima, e_b, e_d, step):
    """True where (e_b, e_d) lies within 1.5 grid steps of one of 'minima'
    (their [E_b, E_d] first) in both parameters: no solve starts there."""
    return np.any([(np.abs(e_b - m[0][0]) <= 1.5 * step[0])
                   & (np.abs(e_d - m[0][1]) <= 1.5 * step[1])
                   for m in minima], axis=0)


def heading_sensitivities(arcs, k_l, k_r, dk_l, dk_r, b, e_b):
    """Max over every run's path of |d yaw / d E_b| and |d yaw / d E_d|
    (rad per unit), with the heading after a sample linear in its counts."""
    after_l = arcs.left_mid + 0.5 * arcs.left
    after_r = arcs.right_mid + 0.5 * arcs.right
    per_e_b = np.max(np.abs(k_r * after_r - k_l * after_l)) / b / e_b
    per_e_d = np.max(np.abs(dk_r * after_r - dk_l * after_l)) / b
    return per_e_b, per_e_d


def grid_points(span, sensitivity):
    n = math.ceil(span * sensitivity / GRID_PHASE_STEP_RAD) + 1
    return int(min(MAX_GRID_POINTS_PER_AXIS, max(1, n)))


def grid_axis(lo, hi, n):
    return np.array([0.5 * (lo + hi)]) if n == 1 else np.linspace(lo, hi, n)


def run_costs(positions, ends, std):
    """Whitened residuals (P, runs, 2) and 0.5 |r|^2 per point and run."""
    r = (positions - ends) / std
    return r, 0.5 * np.sum(r * r, axis=2)


def _neighbour_min(values):
    """Per grid point, the least of its 8 neighbours' values (+inf beyond
    the grid)."""
    n_b, n_d = values.shape
    padded = np.full((n_b + 2, n_d + 2), np.inf)
    padded[1:-1, 1:-1] = values
    shifts = [padded[1 + di:n_b + 1 + di, 1 + dj:n_d + 1 + dj]
              for di in (-1, 0, 1) for dj in (-1, 0, 1) if di or dj]
    return np.min(shifts, axis=0)


def grid_minima(approx, bound, exact, skip):
    """Grid local minima (8-neighbour) as (i, j, cost), lowest first, on
    exact costs, and how many exact costs it took. approx +- bound brackets
    each exact cost (NaN: no bracket); exact(points) gives the exact costs
    (NaN where not finite) of a list of (i, j), in one pass; points where
    'skip' is true are not examined (near a minimum already known)."""
    finite = np.isfinite(approx)
    lower = np.where(finite, approx - bound, -np.inf)
    upper = np.where(finite, approx + bound, np.inf)
    known = np.full(approx.shape, np.nan)
    evaluated = np.zeros(approx.shape, dtype=bool)

    def evaluate(where):
        where &= ~evaluated
        points = np.argwhere(where)
        if len(points):
            known[where] = exact([tuple(p) for p in points])
            evaluated[where] = True
            lower[where] = upper[where] = known[where]

    # Certainly not a minimum: a neighbour certainly lower. The others need
    # their exact cost, and so do their neighbours that may be lower.
    candidate = ~(_neighbour_min(upper) < lower) & ~skip
    evaluate(candidate.copy())
    candidate &= np.isfinite(known)
    cost = np.where(candidate, known, np.nan)
    n_b, n_d = approx.shape
    may_be_lower = np.zeros(approx.shape, dtype=bool)
    for i, j in np.argwhere(candidate):
        block = (slice(max(i - 1, 0), i + 2), slice(max(j - 1, 0), j + 2))
        may_be_lower[block] |= lower[block] < cost[i, j]
    evaluate(may_be_lower)
    # NaN exact costs are never lower (as not c' < c).
    lowest = _neighbour_min(np.where(evaluated & np.isnan(known), np.inf, lower))
    minima = [(i, j, cost[i, j]) for i, j in np.argwhere(candidate)
              if not lowest[i, j] < cost[i, j]]
    return sorted(minima, key=lambda m: m[2]), int(np.sum(evaluated))
