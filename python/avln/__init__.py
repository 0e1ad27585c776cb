"""avln from Python: the Matterport3D / R2R navigation graphs, the simulator's discrete views and
EnvDrop's candidates, the official evaluator, the route sampler and the navigator with a scorer written
in Python. The rendering-free simulator drop-in is the sibling module ``MatterSim``. See docs/python.md.

Every avln error arrives as ``avln.Error`` (a RuntimeError) whose str() is the library's one-line
message "<file>: <item>: <what>"; ``.file`` and ``.item`` hold its parts.
"""
import json
import os

from . import _avln
from ._avln import (Candidate, Dataset, DiscreteMotion, Distances, Episode, Error, FeatureCache,
                    NavigableLocation, ObjectObservations, ObservationFeatures, ObservationSource,
                    Observations, Scan, ScanSet, ShortestPaths, SimState, StepObservation, angle_feature,
                    mp_teacher_action, normalize_heading, panorama_candidates, synthesize, view_elevation,
                    view_heading, view_index)

__all__ = [
    'Candidate', 'Dataset', 'DiscreteMotion', 'Distances', 'Episode', 'Error', 'Evaluation', 'FeatureCache',
    'NavigableLocation', 'Navigator', 'ObjectObservations', 'ObservationFeatures', 'ObservationSource',
    'Observations', 'Scan', 'ScanSet', 'ShortestPaths', 'SimState', 'StepObservation', 'angle_feature',
    'candidates', 'evaluate', 'load_episodes', 'load_scans', 'mp_teacher_action', 'normalize_heading',
    'panorama_candidates', 'run_baseline', 'sample_routes', 'synthesize', 'view_elevation', 'view_heading', 'view_index',
]


def error(file, item, message):
    """An avln.Error with the library's one-line format, for errors raised on the Python side."""
    text = ': '.join(part for part in (str(file), str(item), str(message)) if part)
    err = Error(text)
    err.file, err.item = str(file), str(item)
    return err


def load_scans(directory, scans=None, threads=0):
    """The scans of a connectivity folder (those named, else scans.txt, else every file) with their
    all-pairs shortest paths: ``scans.paths(name).distance(a, b)``, ``.path``, ``.next_hop``, ``.distances``."""
    return ScanSet.load(os.fspath(directory), list(scans or []), threads)


def candidates(scan, viewpoint, view_index):
    """EnvDrop's candidate list of `viewpoint` for an agent at `view_index` (docs/conventions.md 2.6), as
    the dicts of R2R-EnvDrop's ``make_candidate`` without the feature: heading (relative to the agent, not
    wrapped), elevation, normalized_heading, scanId, viewpointId, pointId, distance (the angular distance
    in the view, as EnvDrop names it), idx (the makeAction index in view pointId), in discovery order."""
    out = []
    for c in panorama_candidates(scan, viewpoint, view_index):
        out.append({'heading': c.heading, 'elevation': c.elevation, 'normalized_heading': c.absolute_heading,
                    'scanId': scan.name, 'viewpointId': scan.viewpoint_id(c.ix), 'pointId': c.point_id,
                    'distance': c.angular_distance, 'idx': c.nav_index})
    return out


def _dataset(source, position):
    if isinstance(source, Dataset):
        return source
    if isinstance(source, (str, os.PathLike)):
        return Dataset.load(os.fspath(source))
    if isinstance(source, (list, tuple)):  # R2R path records
        return Dataset.parse(json.dumps(list(source)), 'episodes[%d]' % position)
    raise TypeError('an R2R file, an avln.Dataset or a list of R2R records, not %s' % type(source).__name__)


def load_episodes(*sources):
    """The episodes of R2R-format sources (file paths, avln.Dataset objects, or lists of R2R records),
    every instruction as an Episode ("<path_id>_<j>"), in order."""
    episodes = []
    for position, source in enumerate(sources):
        episodes.extend(_dataset(source, position).episodes)
    return episodes


def _json_default(value):
    if hasattr(value, 'item'):  # numpy scalars
        return value.item()
    if hasattr(value, 'tolist'):
        return value.tolist()
    raise TypeError('%s is not JSON serializable' % type(value).__name__)


def _evaluate(evaluator, results):
    if isinstance(results, (str, os.PathLike)):
        return evaluator.evaluate_file(os.fspath(results))
    return evaluator.evaluate_json(json.dumps(results, default=_json_default), 'results')


def evaluate(scans, datasets, results, variant='mp', dedupe=True, allow_jumps=False, per_item=False):
    """Scores `results` (a results file, list or dict format, .gz too; or the list / dict itself) against
    the episodes of `datasets` (one source or a list, as load_episodes takes them) with the official rules
    (docs/conventions.md 4; variant 'mp' or 'envdrop'). Returns the summary dict with the official metric
    names (num_scored, success_rate, oracle_success_rate, nav_error, oracle_error, length, steps, spl,
    ndtw, sdtw, cls, shortest_path_length_mean); with per_item=True, (summary, scores, warnings) where
    scores holds per-episode columns named as in MP's eval.py (nav_errors, oracle_errors,
    trajectory_lengths, trajectory_steps, shortest_path_lengths) plus instr_id, ndtw, sdtw, cls, success,
    oracle_success, spl."""
    if not isinstance(datasets, (list, tuple)) or (datasets and isinstance(datasets[0], dict)):
        datasets = [datasets]
    evaluator = _avln.Evaluator(scans, [_dataset(d, i) for i, d in enumerate(datasets)], variant, dedupe,
                                allow_jumps)
    out = _evaluate(evaluator, results)
    if per_item:
        return out['summary'], out['scores'], out['warnings']
    return out['summary']


class Evaluation:
    """A drop-in for the official eval script's ``Evaluation``: ``Evaluation(['val_seen']).score(file)``
    returns ``(summary, scores)``. Splits are R2R files, or names resolved as ``<r2r_dir>/R2R_<name>.json``
    (default tasks/R2R/data, as MP's eval.py); the graphs come from `scans` or the `connectivity` folder
    (default ./connectivity). The summary has the official metric names (see evaluate()); scores has
    MP's per-episode columns. Warnings about ignored ids are in ``.warnings`` after score()."""

    def __init__(self, splits, scans=None, connectivity='connectivity', r2r_dir=os.path.join('tasks', 'R2R', 'data'),
                 variant='mp', dedupe=True, allow_jumps=False):
        if isinstance(splits, (str, os.PathLike)):
            splits = [splits]
        files = []
        for split in splits:
            split = os.fspath(split)
            files.append(split if split.endswith(('.json', '.json.gz')) or os.sep in split else
                         os.path.join(r2r_dir, 'R2R_%s.json' % split))
        datasets = [Dataset.load(f) for f in files]
        if scans is None:
            names = sorted({name for d in datasets for name in d.scans()})
            scans = ScanSet.load(os.fspath(connectivity), names)
        self.scans = scans
        self.splits = files
        self._evaluator = _avln.Evaluator(scans, datasets, variant, dedupe, allow_jumps)
        self.instr_ids = list(self._evaluator.expected_ids)
        self.warnings = []

    def score(self, output_file):
        """(summary, scores) of a results file (or the results list / dict itself)."""
        out = _evaluate(self._evaluator, output_file)
        self.warnings = out['warnings']
        self.scores = out['scores']
        return out['summary'], out['scores']


def run_baseline(kind, scans, episodes, seed=0):
    """MP's 'stop', 'shortest' or 'random' agent (docs/conventions.md 5) on the episodes (a list of
    avln.Episode, or sources as load_episodes takes them); official-format results. The shortest agent
    reproduces the official trajectories; the random one uses avln's seeded generator."""
    if isinstance(episodes, (Dataset, str, os.PathLike)):
        episodes = load_episodes(episodes)
    return _avln.run_baseline(kind, scans, list(episodes), seed)


def sample_routes(scans, scan_names=None, count=None, exclude=(), seed=0, min_edges=4, max_edges=6,
                  min_length=5.0, match=(), first_path_id=0):
    """R2R-protocol routes (docs/conventions.md 3.3): `count` routes (None: every candidate) over
    `scan_names` (default: every scan of `scans`), never one of the R2R files in `exclude`, uniform or,
    with `match` (R2R files), following their (edges, length decile) histogram. Returns the R2R-format
    records (path_id, scan, path, heading, distance, instructions: []); same seed, same routes."""
    names = list(scan_names) if scan_names is not None else list(scans.names)
    text, _available = _avln.sample_routes(scans, names, count, [os.fspath(f) for f in exclude], seed, min_edges,
                                           max_edges, min_length, [os.fspath(f) for f in match], first_path_id)
    return json.loads(text)


class Navigator:
    """The lock-step navigator (planners/navigator.hpp) driving a scorer written in Python.

    The scorer is any object with ``begin(episodes)`` (a list of avln.Episode, slot i = episodes[i]) and
    ``score(observations)`` returning, per avln.StepObservation, a vector of K + 1 logits (K candidates in
    EnvDrop order, STOP last; -inf rules an action out); optionally ``end()``, ``reorder(parents)`` and
    ``needs_features`` (bool or method: then pass `observations`, e.g. avln.ObservationFeatures, and read
    ``observation.panorama`` / ``.candidate_features``: float32 views without copies, valid during the
    call only). `choice` is 'argmax', 'sample' (seeded by `seed`) or 'teacher'."""

    def __init__(self, scans, scorer, choice='argmax', max_steps=35, seed=0, observations=None):
        self.scorer = scorer
        self._navigator = _avln.Navigator(scans, scorer, choice, max_steps, seed, observations)

    def run(self, episodes, batch_size=0):
        """Official-format results ({'instr_id', 'trajectory': [(viewpoint, heading, elevation), ...]}) of
        the episodes (a list of avln.Episode, or sources as load_episodes takes them), in one batch or in
        batches of `batch_size`."""
        if isinstance(episodes, (Dataset, str, os.PathLike)):
            episodes = load_episodes(episodes)
        return self._navigator.run(list(episodes), batch_size)
