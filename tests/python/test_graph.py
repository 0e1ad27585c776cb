"""avln's graph bindings: scans, shortest paths, candidates, the angle feature, features, errors."""
import base64
import math

import numpy as np
import pytest

import avln

WORKED_SCAN = '2t7WUuJeko7'
WORKED_VIEWPOINT = 'cc34e9176bfe47ebb23c58c165203134'


def test_both_modules_import():
    import MatterSim
    assert hasattr(MatterSim, 'Simulator') and hasattr(avln, 'Evaluation')


def test_paths_distances_next_hops_agree(world_scans):
    for name in world_scans.names:
        scan, paths = world_scans[name], world_scans.paths(name)
        nodes = [v for v in scan.viewpoint_ids if scan.is_node(v)]
        for a in nodes[:6]:
            row = paths.distances(a)
            assert row.shape == (len(scan),) and row.dtype == np.float64
            assert not row.flags.owndata and not row.flags.writeable  # a view of the C++ table
            for b in nodes:
                walk = paths.path(a, b)
                assert walk[0] == a and walk[-1] == b
                assert sum(scan.edge_length(walk[k - 1], walk[k]) for k in range(1, len(walk))) == \
                    pytest.approx(paths.distance(a, b), abs=1e-9)
                assert row[scan.index(b)] == paths.distance(a, b)
                assert paths.next_hop(a, b) == (walk[1] if len(walk) > 1 else a)
                assert paths.distance(scan.index(a), scan.index(b)) == paths.distance(a, b)


def test_worked_example_of_conventions_2_9(real_scans):
    """docs/conventions.md 2.9: navigable list and candidates of cc34e917 at view 12."""
    scan = real_scans[WORKED_SCAN]
    motion = avln.DiscreteMotion(scan)
    state = motion.new_episode(WORKED_VIEWPOINT, 0.0, 0.0)
    nav = motion.navigable(state)
    assert [scan.viewpoint_id(n.ix)[:8] for n in nav] == ['cc34e917', 'b72b7b78', '53937db0']
    assert nav[1].rel_heading == pytest.approx(0.285148, abs=1e-6)
    assert nav[2].rel_distance == pytest.approx(2.028214, abs=1e-6)
    cands = avln.candidates(scan, WORKED_VIEWPOINT, 12)
    assert [(c['viewpointId'][:8], c['pointId'], c['idx']) for c in cands] == \
        [('b72b7b78', 13, 1), ('53937db0', 23, 1), ('5db6d45b', 14, 1)]
    assert cands[1]['heading'] == pytest.approx(5.983407, abs=1e-6)
    assert cands[2]['distance'] == pytest.approx(0.133404, abs=1e-6)  # EnvDrop's angular 'distance'


def test_angle_feature():
    f = avln.angle_feature(0.5, -0.25)
    assert f.shape == (128,) and f.dtype == np.float32
    expected = np.array([math.sin(0.5), math.cos(0.5), math.sin(-0.25), math.cos(-0.25)] * 32, dtype=np.float32)
    assert np.array_equal(f, expected)
    assert avln.angle_feature(0, 0, size=8).shape == (8,)


def test_errors_are_avln_errors_with_the_one_line_message(world_scans, world):
    name = world_scans.names[0]
    with pytest.raises(avln.Error) as e:
        world_scans.paths(name).path('nope', world_scans[name].viewpoint_ids[0])
    assert str(e.value) == '%s: viewpoint nope: unknown viewpoint' % name
    assert e.value.file == name and e.value.item == 'viewpoint nope'
    assert isinstance(e.value, RuntimeError)
    with pytest.raises(avln.Error, match='unknown scan'):
        world_scans.scan('no_such_scan')
    with pytest.raises(avln.Error, match='index out of range'):
        world_scans[name].viewpoint_id(10 ** 6)
    with pytest.raises(avln.Error, match='not a directory'):
        avln.load_scans(world[0] / 'missing')
    with pytest.raises(avln.Error) as e:
        avln.angle_feature(0, 0, size=6)
    assert '\n' not in str(e.value)


def _write_tsv(path, scans, dim):
    rows = {}
    with open(path, 'w', newline='') as f:
        for name in scans.names:
            scan = scans[name]
            for v in scan.viewpoint_ids:
                if not scan.included(v):
                    continue
                values = (np.arange(36 * dim, dtype=np.float32) % 97 + scan.index(v)).astype(np.float32) / 8
                rows[(name, v)] = values.reshape(36, dim)
                f.write('%s\t%s\t640\t480\t60\t%s\r\n' % (name, v, base64.b64encode(values.tobytes()).decode()))
    return rows


def test_feature_cache_views_without_copies(world_scans, tmp_path):
    dim = 8
    rows = _write_tsv(tmp_path / 'features.tsv', world_scans, dim)
    count = avln.FeatureCache.build(str(tmp_path / 'features.tsv'), str(tmp_path / 'f32.avlnfeat'), dim)
    assert count == len(rows)
    cache = avln.FeatureCache.open(str(tmp_path / 'f32.avlnfeat'))
    (scan, viewpoint), expected = next(iter(rows.items()))
    view = cache.views(scan, viewpoint)
    assert view.shape == (36, dim) and view.dtype == np.float32
    assert not view.flags.owndata and not view.flags.writeable
    assert np.shares_memory(view, cache.views(scan, viewpoint))  # both views of the mapped file
    assert np.array_equal(view, expected)
    del cache  # the view keeps the mapping alive
    assert np.array_equal(view, expected)
    avln.FeatureCache.build(str(tmp_path / 'features.tsv'), str(tmp_path / 'f16.avlnfeat'), dim, float16=True)
    half = avln.FeatureCache.open(str(tmp_path / 'f16.avlnfeat'))
    converted = half.views(scan, viewpoint)
    assert converted.flags.writeable and not np.shares_memory(converted, half.views(scan, viewpoint))  # a new array
    assert np.allclose(converted, expected, rtol=2 ** -11)
    with pytest.raises(avln.Error, match='no features in the cache'):
        half.views(scan, 'nope')
