"""Environment loops written the way the public VLN code bases write them, over any module with
MatterSim's Python API (avln's drop-in, or the networkx-based peer nx_sim.py). Shared by the tests
(tests/python/) and the benchmark (mattersim_bench.py).

* EnvBatch: one simulator per batch slot, in either API generation: 'scalar' (the first release's init()
  and scalar calls, as R2R-EnvDrop's, Speaker-Follower's and the Active VLN code's env.py) or 'batch'
  (setBatchSize(1), initialize() and one-element lists, as HAMT's, DUET's and VLN-BERT's), or 'shared':
  one simulator with setBatchSize(N) (MP's later env.py).
* R2RBatch: reset() / step(actions) with observations holding EnvDrop's candidates, found by the 36-view
  sweep of a separate simulator and cached per viewpoint (EnvDrop's make_candidate), and the MP teacher's
  turn-then-move action (MP's _shortest_path_action).
* shortest_agent(env): MP's ShortestAgent rollout; envdrop_teacher(env): EnvDrop's teacher-forced rollout
  moving to candidates by make_equiv_action (tilt, turn right, move).
"""
import json
import math
import os


def new_simulator(MatterSim, connectivity, generation, batch_size=1):
    """EnvDrop's utils.new_simulator / HAMT's EnvBatch simulator set-up."""
    sim = MatterSim.Simulator()
    sim.setNavGraphPath(connectivity)
    sim.setRenderingEnabled(False)
    sim.setDiscretizedViewingAngles(True)
    sim.setCameraResolution(640, 480)
    sim.setCameraVFOV(math.radians(60))
    if generation == 'scalar':
        sim.init()
    else:
        sim.setBatchSize(batch_size)
        sim.initialize()
    return sim


class SweepSim:
    """One simulator driven with the scalar or the list calls of its generation."""

    def __init__(self, MatterSim, connectivity, generation):
        self.sim = new_simulator(MatterSim, connectivity, generation)
        self.scalar = generation == 'scalar'

    def new_episode(self, scan, viewpoint, heading, elevation):
        if self.scalar:
            self.sim.newEpisode(scan, viewpoint, heading, elevation)
        else:
            self.sim.newEpisode([scan], [viewpoint], [heading], [elevation])

    def make_action(self, index, heading, elevation):
        if self.scalar:
            self.sim.makeAction(index, heading, elevation)
        else:
            self.sim.makeAction([index], [heading], [elevation])

    def state(self):
        return self.sim.getState() if self.scalar else self.sim.getState()[0]


class EnvBatch:
    def __init__(self, MatterSim, connectivity, batch_size, generation):
        self.generation = generation
        if generation == 'shared':
            self.shared = new_simulator(MatterSim, connectivity, 'batch', batch_size)
            self.sims = None
        else:
            self.sims = [SweepSim(MatterSim, connectivity, generation) for _ in range(batch_size)]

    def newEpisodes(self, scanIds, viewpointIds, headings):
        if self.sims is None:
            self.shared.newEpisode(list(scanIds), list(viewpointIds), list(headings), [0] * len(scanIds))
            return
        for sim, scanId, viewpointId, heading in zip(self.sims, scanIds, viewpointIds, headings):
            sim.new_episode(scanId, viewpointId, heading, 0)

    def getStates(self):
        if self.sims is None:
            return self.shared.getState()
        return [sim.state() for sim in self.sims]

    def makeActions(self, actions):
        if self.sims is None:
            indices, headings, elevations = zip(*actions)
            self.shared.makeAction(list(indices), list(headings), list(elevations))
            return
        for sim, (index, heading, elevation) in zip(self.sims, actions):
            sim.make_action(index, heading, elevation)

    def take(self, i, index, heading, elevation):
        """One primitive for slot i alone (EnvDrop's make_equiv_action drives the slots one by one)."""
        if self.sims is None:
            actions = [(0, 0, 0)] * len(self.shared.getState())
            actions[i] = (index, heading, elevation)
            self.makeActions(actions)  # the other slots stay: makeAction(0, 0, 0) changes nothing but step
        else:
            self.sims[i].make_action(index, heading, elevation)

    def state(self, i):
        return self.getStates()[i]


class R2RBatch:
    """MP's R2RBatch with EnvDrop's candidates. `graphs` gives path(scan, a, b) and position(scan, v)."""

    def __init__(self, MatterSim, connectivity, episodes, graphs, batch_size, generation, candidates=True):
        self.env = EnvBatch(MatterSim, connectivity, batch_size, generation)
        self.sim = SweepSim(MatterSim, connectivity, 'scalar' if generation == 'scalar' else 'batch')
        self.data = episodes
        self.graphs = graphs
        self.batch_size = batch_size
        self.with_candidates = candidates
        self.buffered_state_dict = {}
        self.ix = 0
        self.batch = []

    def make_candidate(self, scanId, viewpointId, viewId):
        """EnvDrop's make_candidate, without the visual feature."""
        def _loc_distance(loc):
            return math.sqrt(loc.rel_heading ** 2 + loc.rel_elevation ** 2)
        base_heading = (viewId % 12) * math.radians(30)
        long_id = '%s_%s' % (scanId, viewpointId)
        if long_id not in self.buffered_state_dict:
            adj_dict = {}
            for ix in range(36):
                if ix == 0:
                    self.sim.new_episode(scanId, viewpointId, 0, math.radians(-30))
                elif ix % 12 == 0:
                    self.sim.make_action(0, 1.0, 1.0)
                else:
                    self.sim.make_action(0, 1.0, 0)
                state = self.sim.state()
                assert state.viewIndex == ix
                heading = state.heading - base_heading
                elevation = state.elevation
                for j, loc in enumerate(state.navigableLocations[1:]):
                    distance = _loc_distance(loc)
                    loc_heading = heading + loc.rel_heading
                    loc_elevation = elevation + loc.rel_elevation
                    if loc.viewpointId not in adj_dict or distance < adj_dict[loc.viewpointId]['distance']:
                        adj_dict[loc.viewpointId] = {
                            'heading': loc_heading,
                            'elevation': loc_elevation,
                            'normalized_heading': state.heading + loc.rel_heading,
                            'scanId': scanId,
                            'viewpointId': loc.viewpointId,
                            'pointId': ix,
                            'distance': distance,
                            'idx': j + 1,
                        }
            candidate = list(adj_dict.values())
            self.buffered_state_dict[long_id] = [
                dict((key, c[key]) for key in ['normalized_heading', 'elevation', 'scanId', 'viewpointId',
                                               'pointId', 'idx', 'distance'])
                for c in candidate]
            return candidate
        candidate_new = []
        for c in self.buffered_state_dict[long_id]:
            c_new = c.copy()
            c_new['heading'] = c_new['normalized_heading'] - base_heading
            candidate_new.append(c_new)
        return candidate_new

    def _shortest_path_action(self, state, goalViewpointId):
        """MP's teacher: turn toward the next viewpoint, then move to it."""
        if state.location.viewpointId == goalViewpointId:
            return (0, 0, 0)
        path = self.graphs.path(state.scanId, state.location.viewpointId, goalViewpointId)
        nextViewpointId = path[1]
        for i, loc in enumerate(state.navigableLocations):
            if loc.viewpointId == nextViewpointId:
                if loc.rel_heading > math.pi / 6.0:
                    return (0, 1, 0)
                elif loc.rel_heading < -math.pi / 6.0:
                    return (0, -1, 0)
                elif loc.rel_elevation > math.pi / 6.0 and state.viewIndex // 12 < 2:
                    return (0, 0, 1)
                elif loc.rel_elevation < -math.pi / 6.0 and state.viewIndex // 12 > 0:
                    return (0, 0, -1)
                else:
                    return (i, 0, 0)
        if state.viewIndex // 12 == 0:
            return (0, 0, 1)
        elif state.viewIndex // 12 == 2:
            return (0, 0, -1)
        pos = [state.location.x, state.location.y, state.location.z]
        target = self.graphs.position(state.scanId, nextViewpointId)
        target_rel = [target[k] - pos[k] for k in range(3)]
        target_heading = math.pi / 2.0 - math.atan2(target_rel[1], target_rel[0])
        if target_heading < 0:
            target_heading += 2.0 * math.pi
        if state.heading > target_heading and state.heading - target_heading < math.pi:
            return (0, -1, 0)
        if target_heading > state.heading and target_heading - state.heading > math.pi:
            return (0, -1, 0)
        return (0, 1, 0)

    def _teacher_candidate(self, state, candidate, goal):
        """EnvDrop's _teacher_action: the candidate on the shortest path, len(candidate) to stop."""
        if state.location.viewpointId == goal:
            return len(candidate)
        nextViewpointId = self.graphs.path(state.scanId, state.location.viewpointId, goal)[1]
        for k, c in enumerate(candidate):
            if c['viewpointId'] == nextViewpointId:
                return k
        raise AssertionError('next viewpoint %s is not a candidate' % nextViewpointId)

    def _get_obs(self):
        obs = []
        for i, state in enumerate(self.env.getStates()):
            item = self.batch[i]
            ob = {
                'instr_id': item['instr_id'],
                'scan': state.scanId,
                'viewpoint': state.location.viewpointId,
                'viewIndex': state.viewIndex,
                'heading': state.heading,
                'elevation': state.elevation,
                'step': state.step,
                'navigableLocations': state.navigableLocations,
                'teacher': self._shortest_path_action(state, item['path'][-1]),
            }
            if self.with_candidates:
                candidate = self.make_candidate(state.scanId, state.location.viewpointId, state.viewIndex)
                ob['candidate'] = candidate
                ob['teacher_candidate'] = self._teacher_candidate(state, candidate, item['path'][-1])
            obs.append(ob)
        return obs

    def _next_minibatch(self):
        batch = self.data[self.ix:self.ix + self.batch_size]
        if len(batch) < self.batch_size:
            batch += self.data[:self.batch_size - len(batch)]
        self.ix = (self.ix + self.batch_size) % len(self.data)
        self.batch = batch

    def reset(self):
        self._next_minibatch()
        self.env.newEpisodes([item['scan'] for item in self.batch], [item['path'][0] for item in self.batch],
                             [item['heading'] for item in self.batch])
        return self._get_obs()

    def step(self, actions):
        self.env.makeActions(actions)
        return self._get_obs()


def shortest_agent(env, batches):
    """MP's ShortestAgent over `batches` resets; returns (results, primitives)."""
    results, primitives = [], 0
    for _ in range(batches):
        obs = env.reset()
        traj = [{'instr_id': ob['instr_id'], 'trajectory': [(ob['viewpoint'], ob['heading'], ob['elevation'])]}
                for ob in obs]
        ended = [False] * len(obs)
        while True:
            actions = [ob['teacher'] for ob in obs]
            obs = env.step(actions)
            for i, a in enumerate(actions):
                if a == (0, 0, 0):
                    ended[i] = True
            for i, ob in enumerate(obs):
                if not ended[i]:
                    traj[i]['trajectory'].append((ob['viewpoint'], ob['heading'], ob['elevation']))
                    primitives += 1
            if all(ended):
                break
        results.extend(traj)
    return results, primitives


ENV_ACTIONS = {'left': (0, -1, 0), 'right': (0, 1, 0), 'up': (0, 0, 1), 'down': (0, 0, -1)}


def envdrop_teacher(env, batches, max_action=35):
    """EnvDrop's rollout with teacher feedback: the candidate on the shortest path each step, reached by
    make_equiv_action; returns (results, candidate lists seen as (scan, viewpoint, viewIndex, list))."""
    results, seen = [], []
    for _ in range(batches):
        obs = env.reset()
        traj = [{'instr_id': ob['instr_id'], 'trajectory': [(ob['viewpoint'], ob['heading'], ob['elevation'])]}
                for ob in obs]
        ended = [False] * len(obs)
        for _t in range(max_action):
            for i, ob in enumerate(obs):
                if ended[i]:
                    continue
                seen.append((ob['scan'], ob['viewpoint'], ob['viewIndex'], ob['candidate']))
                action = ob['teacher_candidate']
                if action == len(ob['candidate']):
                    ended[i] = True
                    continue
                make_equiv_action(env.env, i, ob, action, traj[i])
            if all(ended):
                break
            obs = env._get_obs()
        results.extend(traj)
    return results, seen


def make_equiv_action(env, i, ob, action, traj):
    """EnvDrop's make_equiv_action for one slot: tilt to the candidate's row, turn right to its view, move."""
    def take_action(name):
        if isinstance(name, int):
            env.take(i, name, 0, 0)
        else:
            env.take(i, *ENV_ACTIONS[name])
        state = env.state(i)
        traj['trajectory'].append((state.location.viewpointId, state.heading, state.elevation))

    select_candidate = ob['candidate'][action]
    src_point = ob['viewIndex']
    trg_point = select_candidate['pointId']
    src_level = src_point // 12
    trg_level = trg_point // 12
    while src_level < trg_level:
        take_action('up')
        src_level += 1
    while src_level > trg_level:
        take_action('down')
        src_level -= 1
    while env.state(i).viewIndex != trg_point:
        take_action('right')
    assert select_candidate['viewpointId'] == env.state(i).navigableLocations[select_candidate['idx']].viewpointId
    take_action(select_candidate['idx'])


class AvlnGraphs:
    """What the loops ask of the graphs (shortest paths, positions), from an avln.ScanSet."""

    def __init__(self, scans):
        self.scans = scans
        self._paths = {}

    def path(self, scan, a, b):
        paths = self._paths.get(scan)
        if paths is None:
            paths = self._paths[scan] = self.scans.paths(scan)
        return paths.path(a, b)

    def position(self, scan, viewpoint):
        return self.scans[scan].position(viewpoint)


class NxGraphs:
    """The same from networkx, as MP's env.py holds them: the R2R utilities' graphs, all-pairs paths."""

    def __init__(self, connectivity, scans):
        import networkx as nx
        self.graphs, self.positions = {}, {}
        for scan in scans:
            with open(os.path.join(connectivity, '%s_connectivity.json' % scan)) as f:
                data = json.load(f)
            G = nx.Graph()
            positions = {}
            for i, item in enumerate(data):
                if item['included']:
                    positions[item['image_id']] = (item['pose'][3], item['pose'][7], item['pose'][11])
                    for j, conn in enumerate(item['unobstructed']):
                        if conn and data[j]['included']:
                            p, q = item['pose'], data[j]['pose']
                            G.add_edge(item['image_id'], data[j]['image_id'],
                                       weight=((p[3] - q[3]) ** 2 + (p[7] - q[7]) ** 2 + (p[11] - q[11]) ** 2) ** 0.5)
            self.graphs[scan], self.positions[scan] = G, positions
        self.paths = {scan: dict(nx.all_pairs_dijkstra_path(G)) for scan, G in self.graphs.items()}

    def path(self, scan, a, b):
        return self.paths[scan][a][b]

    def position(self, scan, viewpoint):
        return self.positions[scan][viewpoint]
