"""Fixtures of the Python binding tests (run by ctest as `python`): the real data through AVLN_DATA
(else AVLN_DEFAULT_DATA, which ctest sets to the default of tests/CMakeLists.txt; tests that need it skip
when it is absent) and a small synthetic world generated once per session."""
import gzip
import json
import os
import pathlib
import sys

import pytest

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / 'bench' / 'python'))  # vln_envs.py, the environment loops

import avln  # noqa: E402
from vln_envs import AvlnGraphs  # noqa: E402,F401  (the tests' graphs)


def _data_dir():
    for name in ('AVLN_DATA', 'AVLN_DEFAULT_DATA'):
        value = os.environ.get(name)
        if value:
            return pathlib.Path(value)
    return None


@pytest.fixture(scope='session')
def data():
    d = _data_dir()
    if d is None or not (d / 'connectivity').is_dir():
        pytest.skip('real data not found (set AVLN_DATA)')
    return d


@pytest.fixture(scope='session')
def real_scans(data):
    return avln.load_scans(data / 'connectivity')


@pytest.fixture(scope='session')
def world(tmp_path_factory):
    """A 4-house synthetic world (3 training houses) in the real formats."""
    out = tmp_path_factory.mktemp('world')
    summary = avln.synthesize(out, seed=11, houses=4, unseen=1, train_paths_per_house=6, val_seen_paths_per_house=4,
                              val_unseen_paths_per_house=3, test_paths_per_house=2)
    return out, summary


@pytest.fixture(scope='session')
def world_scans(world):
    return avln.load_scans(world[0] / 'connectivity')


def read_json(path):
    path = str(path)
    opener = gzip.open if path.endswith('.gz') else open
    with opener(path, 'rt') as f:
        return json.load(f)


def r2r_episodes(path):
    """MP's R2RBatch expansion of an R2R file: one item per instruction."""
    items = []
    for item in read_json(path):
        for j, _ in enumerate(item['instructions']):
            items.append({'instr_id': '%s_%d' % (item['path_id'], j), 'scan': item['scan'], 'path': item['path'],
                          'heading': item['heading']})
    return items
