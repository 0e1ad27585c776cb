"""The networkx-based Python peer of avln's MatterSim drop-in: a rendering-free simulator written in
plain Python over the R2R utilities' networkx graphs (graph_reference.load_nav_graphs), with MatterSim's
Python API in both generations (scalar after init(), lists after initialize()), discretized views only.
It follows docs/conventions.md 2.2-2.4 in double precision on float32-rounded positions (the simulator
computes in float32, so a tie in the sort or a neighbour on the field-of-view border can differ in
rare cases). It exists to time the same environment loop against avln's MatterSim (mattersim_bench.py).
"""
import json
import math
import os
import struct

import networkx as nx

HEADING_STEP = math.pi * 2.0 / 12
ELEVATION_STEP = math.pi / 6.0


def _f32(x):
    return struct.unpack('f', struct.pack('f', x))[0]


class _Scan:
    def __init__(self, directory, scan_id):
        with open(os.path.join(directory, '%s_connectivity.json' % scan_id)) as f:
            data = json.load(f)
        self.graph = nx.Graph()
        self.ids = [item['image_id'] for item in data]
        self.included = [item['included'] for item in data]
        self.positions = [tuple(_f32(item['pose'][k]) for k in (3, 7, 11)) for item in data]
        for i, item in enumerate(data):
            if not item['included']:
                continue
            for j, conn in enumerate(item['unobstructed']):
                if conn and data[j]['included']:
                    p, q = item['pose'], data[j]['pose']
                    weight = ((p[3] - q[3]) ** 2 + (p[7] - q[7]) ** 2 + (p[11] - q[11]) ** 2) ** 0.5
                    self.graph.add_edge(item['image_id'], data[j]['image_id'], weight=weight)
        self.index = {vp: i for i, vp in enumerate(self.ids)}
        # The simulator scans its adjacency in index order.
        self.neighbors = {vp: sorted(self.index[n] for n in self.graph[vp]) for vp in self.graph}


class _ViewPoint:
    __slots__ = ('viewpointId', 'ix', 'x', 'y', 'z', 'rel_heading', 'rel_elevation', 'rel_distance')

    def __init__(self, viewpointId, ix, pos, rel_heading, rel_elevation, rel_distance):
        self.viewpointId, self.ix = viewpointId, ix
        self.x, self.y, self.z = pos
        self.rel_heading, self.rel_elevation, self.rel_distance = rel_heading, rel_elevation, rel_distance

    @property
    def point(self):
        return (self.x, self.y, self.z)


class _State:
    __slots__ = ('scanId', 'step', 'location', 'heading', 'elevation', 'viewIndex', 'navigableLocations', 'rgb')


_scans = {}


def _scan(directory, scan_id):
    key = (directory, scan_id)
    if key not in _scans:
        _scans[key] = _Scan(directory, scan_id)
    return _scans[key]


def _snap(heading, elevation):
    h = math.fmod(heading, 2.0 * math.pi)
    while h < 0.0:
        h += 2.0 * math.pi
    step = int(math.floor(h / HEADING_STEP + 0.5)) % 12
    row = 0 if elevation < -ELEVATION_STEP / 2.0 else 2 if elevation > ELEVATION_STEP / 2.0 else 1
    return step * HEADING_STEP, (row - 1) * ELEVATION_STEP, 12 * row + step


class Simulator:
    def __init__(self):
        self.width, self.height, self.vfov = 320, 240, 0.8
        self.nav_graph_path = 'connectivity'
        self.batch_size = 1
        self.batched = True
        self.slots = []

    def setCameraResolution(self, width, height):
        self.width, self.height = width, height

    def setCameraVFOV(self, vfov):
        self.vfov = vfov

    def setNavGraphPath(self, path):
        self.nav_graph_path = path

    def setBatchSize(self, size):
        self.batch_size = size

    def setRenderingEnabled(self, value):
        pass

    def setDiscretizedViewingAngles(self, value):
        assert value, 'only discretized viewing angles'

    def setPreloadingEnabled(self, value):
        pass

    def init(self):
        self.batched = False
        self._start()

    def initialize(self):
        self.batched = True
        self._start()

    def _start(self):
        self.directory = os.path.abspath(self.nav_graph_path)
        self.cos_half_fov = math.cos(self.vfov * self.width / self.height / 2.0)

    def newEpisode(self, scanId, viewpointId, heading, elevation):
        if isinstance(scanId, str):
            self.batched = False
            scanId, viewpointId, heading, elevation = [scanId], [viewpointId], [heading], [elevation]
        else:
            self.batched = True
        self.slots = []
        for s, v, h, e in zip(scanId, viewpointId, heading, elevation):
            scan = _scan(self.directory, s)
            assert scan.included[scan.index[v]], 'excluded viewpoint'
            hh, ee, view = _snap(h, e)
            self.slots.append({'scan': scan, 'scanId': s, 'ix': scan.index[v], 'heading': hh, 'elevation': ee,
                               'viewIndex': view, 'step': 0, 'state': None})

    def _navigable(self, slot):
        scan, here = slot['scan'], slot['ix']
        ox, oy, oz = scan.positions[here]
        adjusted = math.pi / 2.0 - slot['heading']
        cam_x, cam_y = math.cos(adjusted), math.sin(adjusted)
        out = [_ViewPoint(scan.ids[here], here, scan.positions[here], 0.0, 0.0, 0.0)]
        for n in scan.neighbors.get(scan.ids[here], ()):
            px, py, pz = scan.positions[n]
            tx, ty, tz = px - ox, py - oy, pz - oz
            xy = math.sqrt(tx * tx + ty * ty)
            if xy == 0.0:
                continue
            if not (tx / xy * cam_x + ty / xy * cam_y >= self.cos_half_fov):
                continue
            out.append(_ViewPoint(scan.ids[n], n, scan.positions[n],
                                  math.atan2(tx * cam_y - ty * cam_x, tx * cam_x + ty * cam_y),
                                  math.atan2(tz, xy) - slot['elevation'], math.sqrt(tx * tx + ty * ty + tz * tz)))
        out.sort(key=lambda loc: math.sqrt(loc.rel_heading ** 2 + loc.rel_elevation ** 2))
        return out

    def _state(self, slot):
        if slot['state'] is None:
            s = _State()
            s.scanId, s.step = slot['scanId'], slot['step']
            s.heading, s.elevation, s.viewIndex = slot['heading'], slot['elevation'], slot['viewIndex']
            s.navigableLocations = self._navigable(slot)
            s.location = s.navigableLocations[0]
            s.rgb = None
            slot['state'] = s
        return slot['state']

    def makeAction(self, index, heading, elevation):
        if not isinstance(index, (list, tuple)):
            index, heading, elevation = [index], [heading], [elevation]
        for slot, i, h, e in zip(self.slots, index, heading, elevation):
            if i != 0:
                slot['ix'] = self._state(slot).navigableLocations[i].ix
            dh = HEADING_STEP if h > 0 else -HEADING_STEP if h < 0 else 0.0
            de = ELEVATION_STEP if e > 0 else -ELEVATION_STEP if e < 0 else 0.0
            slot['heading'], slot['elevation'], slot['viewIndex'] = _snap(slot['heading'] + dh, slot['elevation'] + de)
            slot['step'] += 1
            slot['state'] = None

    def getState(self):
        states = [self._state(slot) for slot in self.slots]
        return states if self.batched else states[0]
