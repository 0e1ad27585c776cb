"""The MatterSim drop-in, in both API generations: state fields, the simulator's test vectors, errors,
and environment loops written like the public VLN code bases (vln_envs.py) reproducing the official
shortest-path trajectories, EnvDrop's candidate lists and the navigator's teacher-forced walks."""
import math

import numpy as np
import pytest

import avln
import MatterSim
import vln_envs
from conftest import AvlnGraphs, r2r_episodes, read_json

GENERATIONS = ['scalar', 'batch', 'shared']


def _simulator(connectivity, batch_size=1, scalar=False):
    sim = MatterSim.Simulator()
    sim.setNavGraphPath(str(connectivity))
    sim.setRenderingEnabled(False)
    sim.setDiscretizedViewingAngles(True)
    sim.setCameraResolution(640, 480)
    sim.setCameraVFOV(math.radians(60))
    sim.setPreloadingEnabled(True)
    if scalar:
        sim.init()
    else:
        sim.setBatchSize(batch_size)
        sim.initialize()
    return sim


def _start(world_scans):
    name = world_scans.names[0]
    scan = world_scans[name]
    viewpoint = next(v for v in scan.viewpoint_ids if scan.is_node(v))
    return name, scan, viewpoint


def test_scalar_api_state(world, world_scans):
    name, scan, viewpoint = _start(world_scans)
    sim = _simulator(world[0] / 'connectivity', scalar=True)
    sim.newEpisode(name, viewpoint, 0.3, 0.0)
    state = sim.getState()
    assert state.scanId == name and state.step == 0 and state.viewIndex == 13
    assert state.heading == pytest.approx(math.radians(30)) and state.elevation == 0
    loc = state.location
    assert loc.viewpointId == viewpoint and loc.ix == scan.index(viewpoint)
    assert (loc.rel_heading, loc.rel_elevation, loc.rel_distance) == (0, 0, 0)
    assert loc.point == (loc.x, loc.y, loc.z)
    assert (loc.x, loc.y, loc.z) == pytest.approx(scan.position(viewpoint), abs=1e-5)  # float32 positions
    assert state.navigableLocations[0].viewpointId == viewpoint
    keys = [math.hypot(l.rel_heading, l.rel_elevation) for l in state.navigableLocations]
    assert keys == sorted(keys)
    assert set(l.viewpointId for l in state.navigableLocations[1:]) <= set(scan.neighbors(viewpoint))
    assert state.rgb.size == 0 and state.depth.size == 0
    # Turn until something is navigable, then move to it.
    for _ in range(12):
        if len(sim.getState().navigableLocations) > 1:
            break
        sim.makeAction(0, 1.0, 0)
    target = sim.getState().navigableLocations[1].viewpointId
    before = sim.getState()
    sim.makeAction(1, 0, 0)
    after = sim.getState()
    assert after.location.viewpointId == target and after.heading == before.heading
    assert after.step == before.step + 1
    assert sim.getState() is after  # the same snapshot until the next action


def test_test_vectors_of_the_simulator(world, world_scans):
    """MP's unit test (docs/conventions.md 2.2): (10, 10) deg snaps to view 12; (-20, 0) gives (330, 0),
    view 23; (-360, -36) gives (300, -30), view 10."""
    name, _, viewpoint = _start(world_scans)
    sim = _simulator(world[0] / 'connectivity')
    sim.newEpisode([name], [viewpoint], [math.radians(10)], [math.radians(10)])
    state = sim.getState()[0]
    assert (state.viewIndex, state.heading, state.elevation) == (12, 0, 0)
    sim.makeAction([0], [math.radians(-20)], [0])
    state = sim.getState()[0]
    assert state.viewIndex == 23 and state.heading == pytest.approx(math.radians(330))
    sim.makeAction([0], [math.radians(-360)], [math.radians(-36)])
    state = sim.getState()[0]
    assert state.viewIndex == 10 and state.heading == pytest.approx(math.radians(300))
    assert state.elevation == pytest.approx(math.radians(-30)) and state.step == 2


def test_batched_api(world, world_scans):
    names = world_scans.names[:3]
    viewpoints = [next(v for v in world_scans[n].viewpoint_ids if world_scans[n].is_node(v)) for n in names]
    sim = _simulator(world[0] / 'connectivity', batch_size=3)
    sim.newEpisode(names, viewpoints, [0.0, math.pi / 2, math.pi], [0.0] * 3)
    states = sim.getState()
    assert isinstance(states, list) and [s.scanId for s in states] == names
    assert [s.viewIndex for s in states] == [12, 15, 18]
    sim.makeAction(np.array([0, 0, 0]), np.array([1.0, -1.0, 0.0]), [0, 1, -1])  # numpy arguments work too
    assert [s.viewIndex for s in sim.getState()] == [13, 26, 6]
    sim.newRandomEpisode(names)
    assert [s.scanId for s in sim.getState()] == names


def test_errors(world, world_scans):
    name, _, viewpoint = _start(world_scans)
    sim = MatterSim.Simulator()
    sim.setNavGraphPath(str(world[0] / 'connectivity'))
    with pytest.raises(avln.Error, match='only discretized viewing angles'):
        sim.initialize()
    sim.setDiscretizedViewingAngles(True)
    with pytest.raises(avln.Error, match='initialize'):
        sim.newEpisode([name], [viewpoint], [0], [0])
    sim.setBatchSize(2)
    sim.initialize()
    with pytest.raises(avln.Error, match='batchSize'):
        sim.newEpisode([name], [viewpoint], [0], [0])
    with pytest.raises(avln.Error) as e:
        sim.newEpisode([name, name], [viewpoint, 'nope'], [0, 0], [0, 0])
    assert str(e.value) == '%s: viewpoint nope: unknown viewpoint' % name
    sim.newEpisode([name, name], [viewpoint, viewpoint], [0, 0], [0, 0])
    with pytest.raises(avln.Error, match='invalid action index 99'):
        sim.makeAction([99, 0], [0, 0], [0, 0])
    with pytest.raises(avln.Error):
        sim.newEpisode(['no_such_scan'] * 2, [viewpoint] * 2, [0, 0], [0, 0])


@pytest.mark.parametrize('generation', GENERATIONS)
def test_envdrop_loop_matches_the_navigator_and_the_candidates(world, world_scans, generation):
    """EnvDrop's teacher-forced rollout over MatterSim (36-view sweep candidates, make_equiv_action) gives
    the navigator's teacher walks exactly, and every candidate list equals avln's."""
    episodes = r2r_episodes(world[0] / 'R2R' / 'R2R_val_seen.json')
    env = vln_envs.R2RBatch(MatterSim, str(world[0] / 'connectivity'), episodes, AvlnGraphs(world_scans),
                            len(episodes), generation)
    results, seen = vln_envs.envdrop_teacher(env, 1)

    class Zeros:
        def begin(self, episodes):
            pass

        def score(self, observations):
            return [np.zeros(len(o.candidates) + 1, dtype=np.float32) for o in observations]

    navigator = avln.Navigator(world_scans, Zeros(), choice='teacher')
    expected = navigator.run(avln.load_episodes(world[0] / 'R2R' / 'R2R_val_seen.json'))
    assert [r['instr_id'] for r in results] == [r['instr_id'] for r in expected]
    for got, want in zip(results, expected):
        assert got['trajectory'] == want['trajectory'], got['instr_id']
    assert len(seen) > len(episodes)
    for scan, viewpoint, view, candidate in seen:
        ours = avln.candidates(world_scans[scan], viewpoint, view)
        assert [c['viewpointId'] for c in candidate] == [c['viewpointId'] for c in ours]
        for c, o in zip(candidate, ours):
            assert (c['pointId'], c['idx'], c['elevation'], c['distance'], c['normalized_heading']) == \
                (o['pointId'], o['idx'], o['elevation'], o['distance'], o['normalized_heading'])
            assert c['heading'] == pytest.approx(o['heading'], abs=1e-12)  # (a - b) + c against (a + c) - b


@pytest.mark.parametrize('generation', GENERATIONS)
def test_shortest_agent_loop_matches_the_baseline(world, world_scans, generation):
    """MP's ShortestAgent over MatterSim on the synthetic world gives avln's shortest-path baseline (the
    one that reproduces the official file), and its Python teacher is avln's MP teacher at every step."""
    split = world[0] / 'R2R' / 'R2R_train.json'
    episodes = r2r_episodes(split)
    env = vln_envs.R2RBatch(MatterSim, str(world[0] / 'connectivity'), episodes, AvlnGraphs(world_scans), 16,
                            generation, candidates=False)
    teacher, checked = env._shortest_path_action, []

    def checked_teacher(state, goal):  # the loop's teacher against avln's, state by state
        motion = avln.DiscreteMotion(world_scans[state.scanId])
        s = motion.new_episode(state.location.viewpointId, state.heading, state.elevation)
        assert avln.mp_teacher_action(world_scans, motion, s, goal) == teacher(state, goal)
        checked.append(1)
        return teacher(state, goal)

    env._shortest_path_action = checked_teacher
    results, _ = vln_envs.shortest_agent(env, (len(episodes) + 15) // 16)
    ours = {}
    for r in results:
        ours.setdefault(r['instr_id'], r['trajectory'])
    baseline = avln.run_baseline('shortest', world_scans, split)
    assert len(ours) == len(baseline) == len(episodes) and len(checked) > len(episodes)
    for item in baseline:
        assert ours[item['instr_id']] == item['trajectory'], item['instr_id']


@pytest.mark.parametrize('generation', GENERATIONS)
def test_shortest_agent_reproduces_the_official_trajectories(data, real_scans, generation):
    """MP's ShortestAgent over MatterSim (turn-then-move teacher, EnvDrop candidates computed at every
    step) gives reference/val_seen/shortest_agent.json.gz exactly: viewpoints, headings, elevations."""
    episodes = r2r_episodes(data / 'R2R' / 'R2R_val_seen.json')
    batch_size = 64
    env = vln_envs.R2RBatch(MatterSim, str(data / 'connectivity'), episodes, AvlnGraphs(real_scans), batch_size,
                            generation)
    results, _ = vln_envs.shortest_agent(env, (len(episodes) + batch_size - 1) // batch_size)
    ours = {}
    for r in results:
        ours.setdefault(r['instr_id'], [list(e) for e in r['trajectory']])
    reference = read_json(data / 'reference' / 'val_seen' / 'shortest_agent.json.gz')
    assert len(reference) == 1021 and len(ours) == 1021
    for item in reference:
        assert ours[item['instr_id']] == item['trajectory'], item['instr_id']


@pytest.mark.parametrize('generation', ['scalar', 'batch'])
def test_envdrop_loop_on_val_seen(data, real_scans, generation):
    """The same EnvDrop loop on the real val_seen split: the navigator's teacher walks and avln's
    candidate lists, at every viewpoint the walks observe."""
    episodes = r2r_episodes(data / 'R2R' / 'R2R_val_seen.json')
    env = vln_envs.R2RBatch(MatterSim, str(data / 'connectivity'), episodes, AvlnGraphs(real_scans), 128, generation)
    results, seen = vln_envs.envdrop_teacher(env, (len(episodes) + 127) // 128)

    class Zeros:
        def begin(self, episodes):
            pass

        def score(self, observations):
            return [np.zeros(o.stop_action + 1, dtype=np.float32) for o in observations]

    expected = {r['instr_id']: r['trajectory']
                for r in avln.Navigator(real_scans, Zeros(), choice='teacher').run(
                    avln.load_episodes(data / 'R2R' / 'R2R_val_seen.json'))}
    assert len(expected) == 1021
    for r in results:
        assert r['trajectory'] == expected[r['instr_id']], r['instr_id']
    for scan, viewpoint, view, candidate in seen:
        ours = avln.candidates(real_scans[scan], viewpoint, view)
        assert [(c['viewpointId'], c['pointId'], c['idx']) for c in candidate] == \
            [(c['viewpointId'], c['pointId'], c['idx']) for c in ours]
