"""The navigator driving scorers written in Python, with features as numpy views; the route sampler."""
import numpy as np
import pytest

import avln


class TeacherLogits:
    """Logit 0 for the teacher's action, -inf elsewhere: argmax follows the shortest path."""

    def __init__(self):
        self.begun, self.ended, self.steps = 0, 0, 0

    def begin(self, episodes):
        assert all(isinstance(e, avln.Episode) for e in episodes)
        self.begun += 1

    def score(self, observations):
        self.steps += 1
        out = []
        for o in observations:
            logits = np.full(o.stop_action + 1, -np.inf, dtype=np.float32)
            logits[o.teacher_action] = 0
            out.append(logits)
        return out

    def end(self):
        self.ended += 1


def test_python_scorer_drives_the_navigator(world, world_scans):
    split = world[0] / 'R2R' / 'R2R_val_seen.json'
    scorer = TeacherLogits()
    results = avln.Navigator(world_scans, scorer).run(split, batch_size=5)
    episodes = avln.load_episodes(split)
    assert [r['instr_id'] for r in results] == [e.instr_id for e in episodes]
    assert scorer.begun == scorer.ended == (len(episodes) + 4) // 5 and scorer.steps > 0
    summary = avln.evaluate(world_scans, split, results, variant='envdrop')
    assert summary['success_rate'] == 1 and summary['spl'] == pytest.approx(1)


def test_features_reach_the_scorer_as_views(world, world_scans):
    objects = avln.ObjectObservations.load(world[0] / 'BBox', world_scans)
    features = avln.ObservationFeatures(objects)
    assert features.feature_size == objects.dim + 128
    seen = []

    class Looking(TeacherLogits):
        needs_features = True

        def score(self, observations):
            for o in observations:
                pano, cand = o.panorama, o.candidate_features
                assert pano.shape == (36, features.feature_size) and pano.dtype == np.float32
                assert cand.shape == (o.stop_action + 1, features.feature_size)
                assert not pano.flags.owndata and not pano.flags.writeable
                assert not cand[-1].any()  # STOP row: zeros
                assert np.array_equal(pano[:, :objects.dim], objects.views(o.scan, o.viewpoint))
                assert np.array_equal(cand[0, objects.dim:],
                                      avln.angle_feature(o.candidates[0].heading, o.candidates[0].elevation))
                seen.append(o.viewpoint)
            return super().score(observations)

    episodes = avln.load_episodes(world[0] / 'R2R' / 'R2R_val_seen.json')[:4]
    avln.Navigator(world_scans, Looking(), observations=features).run(episodes)
    assert len(seen) >= 4


def test_scorer_errors_propagate(world, world_scans):
    episodes = avln.load_episodes(world[0] / 'R2R' / 'R2R_val_seen.json')[:3]

    class Raising(TeacherLogits):
        def score(self, observations):
            raise ValueError('scorer failed')

    scorer = Raising()
    with pytest.raises(ValueError, match='scorer failed'):
        avln.Navigator(world_scans, scorer).run(episodes)
    assert scorer.ended == 1  # end() still closes the batch

    class Short(TeacherLogits):
        def score(self, observations):
            return [np.zeros(1, dtype=np.float32) for _ in observations]

    with pytest.raises(avln.Error, match='logits'):
        avln.Navigator(world_scans, Short()).run(episodes)
    with pytest.raises(avln.Error, match='choice'):
        avln.Navigator(world_scans, Short(), choice='best')
    with pytest.raises(avln.Error, match='features'):
        class Needs(TeacherLogits):
            needs_features = True
        avln.Navigator(world_scans, Needs()).run(episodes)


def test_sample_routes_follows_the_protocol(world, world_scans):
    routes = avln.sample_routes(world_scans, count=20, seed=3, first_path_id=1000)
    assert len(routes) == 20 and [r['path_id'] for r in routes] == list(range(1000, 1020))
    assert routes == avln.sample_routes(world_scans, count=20, seed=3, first_path_id=1000)
    for r in routes:
        paths, scan = world_scans.paths(r['scan']), world_scans[r['scan']]
        assert 4 <= len(r['path']) - 1 <= 6
        assert r['path'] == paths.path(r['path'][0], r['path'][-1])
        assert paths.distance(r['path'][0], r['path'][-1]) >= 5.0
        assert 0 <= r['heading'] < 2 * np.pi and r['instructions'] == []
        assert all(scan.is_node(v) for v in r['path'])
    every = avln.sample_routes(world_scans)
    split = world[0] / 'R2R' / 'R2R_train.json'
    kept = avln.sample_routes(world_scans, exclude=[split])
    train = {(e.scan, e.path[0], e.path[-1]) for e in avln.load_episodes(split)}
    assert not any((r['scan'], r['path'][0], r['path'][-1]) in train for r in kept)
    assert len(kept) < len(every)
    with pytest.raises(avln.Error, match='unknown scan'):
        avln.sample_routes(world_scans, ['nope'], count=1)
