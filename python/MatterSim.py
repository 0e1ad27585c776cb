"""A rendering-free drop-in for the Matterport3D simulator's Python API (MatterSim), over avln.

Both API generations that public VLN code calls work on one ``Simulator`` class:

* the first release's scalar API (R2R-EnvDrop, Speaker-Follower, Active VLN): ``init()``,
  ``newEpisode(scanId, viewpointId, heading, elevation)``, ``makeAction(index, heading, elevation)``,
  ``getState()`` returning one state;
* the batched API of later releases (HAMT, DUET, VLN-BERT): ``initialize()``,
  ``newEpisode(scanIds, viewpointIds, headings, elevations)``, ``makeAction(indices, headings,
  elevations)``, ``getState()`` returning a list of ``batchSize`` states.

Which one a call means is read from its arguments (strings and numbers, or sequences); getState()
answers in the form of the last newEpisode(). States carry scanId, location (viewpointId, ix, x, y, z,
rel_heading, rel_elevation, rel_distance; ``point`` = (x, y, z) as the first release named it),
viewIndex, heading, elevation, step and navigableLocations, computed by avln's model of the simulator's
discretized-view mode (docs/conventions.md 2). Nothing is rendered: ``rgb`` and ``depth`` are empty
arrays, and only discretized viewing angles are modelled (docs/python.md).
"""
import math
import os
import random

import avln
from avln import _avln

__all__ = ['Simulator', 'SimState', 'ViewPoint']
__version__ = '0.1-avln'

ViewPoint = _avln.ViewPoint
SimState = _avln.SimulatorState
ViewPoint.point = property(lambda self: (self.x, self.y, self.z), doc='(x, y, z), the first release\'s name')


def _empty_image(channels, dtype):
    import numpy  # only when asked for: the simulator itself needs no numpy
    return numpy.zeros((0, 0, channels), dtype=dtype)


SimState.rgb = property(lambda self: _empty_image(3, 'uint8'), doc='empty (0, 0, 3) uint8: nothing is rendered')
SimState.depth = property(lambda self: _empty_image(1, 'uint16'), doc='empty (0, 0, 1) uint16: nothing is rendered')

# Scans and motion models shared by every Simulator of the process (EnvDrop builds one per batch slot).
_scans = {}
_motions = {}


def _scan(directory, scan_id):
    key = (directory, scan_id)
    scan = _scans.get(key)
    if scan is None:
        scan = _avln.Scan.load(os.path.join(directory, '%s_connectivity.json' % scan_id))
        _scans[key] = scan
    return scan


_NUMBERS = (int, float)  # the scalar calls' fast path: plain Python numbers


def _is_sequence(value):
    cls = type(value)
    if cls is list or cls is tuple:
        return True
    return cls is not str and cls is not bytes and hasattr(value, '__len__')


class Simulator:
    """MatterSim's Simulator without rendering. Defaults as the simulator's: 320x240, VFOV 0.8 rad,
    navigation graphs in ./connectivity, batch size 1, continuous viewing angles (which are not modelled:
    call setDiscretizedViewingAngles(True), as VLN code does, before init() / initialize())."""

    def __init__(self):
        self._width, self._height, self._vfov = 320, 240, 0.8
        self._nav_graph_path = 'connectivity'
        self._dataset_path = None
        self._discretized = False
        self._rendering = True
        self._depth = False
        self._preloading = False
        self._restricted = True
        self._batch_size = 1
        self._elevation_limits = (-0.94, 0.94)
        self._rng = random.Random(0)
        self._initialized = False
        self._batched = True
        self._directory = None
        self._slots = []  # per batch slot: [motion, avln.SimState, cached state or None, MatterSimScan]

    # -- settings (before init / initialize) --------------------------------------------------------
    def setCameraResolution(self, width, height):
        self._width, self._height = int(width), int(height)

    def setCameraVFOV(self, vfov):
        self._vfov = float(vfov)

    def setNavGraphPath(self, path):
        self._nav_graph_path = os.fspath(path)

    def setDatasetPath(self, path):
        """Accepted for compatibility; there are no images to read."""
        self._dataset_path = os.fspath(path)

    def setDiscretizedViewingAngles(self, value):
        self._discretized = bool(value)

    def setRenderingEnabled(self, value):
        """Accepted; nothing is rendered either way (rgb stays empty)."""
        self._rendering = bool(value)

    def setDepthEnabled(self, value):
        self._depth = bool(value)

    def setPreloadingEnabled(self, value):
        """With True, initialize() loads every navigation graph of the folder at once."""
        self._preloading = bool(value)

    def setRestrictedNavigation(self, value):
        self._restricted = bool(value)

    def setElevationLimits(self, min_elevation, max_elevation):
        """Accepted; limits play no part in discretized-view mode (docs/conventions.md 2.2)."""
        self._elevation_limits = (float(min_elevation), float(max_elevation))

    def setBatchSize(self, size):
        if int(size) < 1:
            raise avln.error('MatterSim', 'setBatchSize', 'the batch size must be at least 1')
        self._batch_size = int(size)

    def setCacheSize(self, size):
        """Accepted; there is no texture cache."""

    def setSeed(self, seed):
        self._rng.seed(seed)

    # -- life cycle ---------------------------------------------------------------------------------
    def initialize(self):
        """Later releases' start: getState() returns a list."""
        self._start(batched=True)

    def init(self):
        """The first release's start: getState() returns one state."""
        self._start(batched=False)

    def _start(self, batched):
        if not self._discretized:
            raise avln.error('MatterSim', 'setDiscretizedViewingAngles',
                             'only discretized viewing angles are modelled: call setDiscretizedViewingAngles(True)'
                             ' before initialize()')
        self._directory = os.path.abspath(self._nav_graph_path)
        if not os.path.isdir(self._directory):
            raise avln.error(self._nav_graph_path, 'setNavGraphPath', 'not a directory')
        if self._preloading:
            for name in _scan_names(self._directory):
                _scan(self._directory, name)
        self._batched = batched
        self._initialized = True
        self._slots = []

    def close(self):
        self._initialized = False
        self._slots = []

    def resetTimers(self):
        pass

    def timingInfo(self):
        return ''

    # -- episodes -----------------------------------------------------------------------------------
    def _motion(self, scan_id):
        key = (self._directory, scan_id, self._width, self._height, self._vfov, self._restricted)
        motion = _motions.get(key)
        if motion is None:
            motion = _avln.DiscreteMotion(_scan(self._directory, scan_id), self._width, self._height, self._vfov,
                                          self._restricted)
            motion = _motions[key] = (motion, _avln.MatterSimScan(motion))
        return motion

    def _check_initialized(self, call):
        if not self._initialized:
            raise avln.error('MatterSim', call, 'call initialize() (or init()) first')

    def _batch_arguments(self, call, *columns):
        sequences = [_is_sequence(c) for c in columns]
        if all(sequences):
            n = self._batch_size
            if any(len(c) != n for c in columns):
                raise avln.error('MatterSim', call, 'every argument must have batchSize (%d) entries, got %s' %
                                 (n, ', '.join(str(len(c)) for c in columns)))
            return True, columns
        if any(sequences):
            raise avln.error('MatterSim', call, 'give either single values or one sequence per argument')
        if self._batch_size != 1:
            raise avln.error('MatterSim', call, 'single values need batchSize 1 (it is %d)' % self._batch_size)
        return False, [(c,) for c in columns]

    def newEpisode(self, scanId, viewpointId, heading=0.0, elevation=0.0):
        """Starts episodes: one (scalars) or batchSize (sequences). Headings in radians, clockwise from +y;
        the state snaps to the 30-degree grid."""
        self._check_initialized('newEpisode')
        self._batched, (scans, viewpoints, headings, elevations) = self._batch_arguments(
            'newEpisode', scanId, viewpointId, heading, elevation)
        slots = []
        for scan_id, viewpoint, h, e in zip(scans, viewpoints, headings, elevations):
            motion, states = self._motion(scan_id)
            slots.append([motion, motion.new_episode(viewpoint, h, e), None, states])
        self._slots = slots

    def newRandomEpisode(self, scanIds):
        """Episodes at a random included viewpoint of each scan with a random heading (avln's generator,
        setSeed seeds it)."""
        self._check_initialized('newRandomEpisode')
        batched = _is_sequence(scanIds)
        scans = list(scanIds) if batched else [scanIds]
        viewpoints, headings = [], []
        for scan_id in scans:
            scan = _scan(self._directory, scan_id)
            included = [ix for ix in range(len(scan)) if scan.included(ix)]
            viewpoints.append(scan.viewpoint_id(self._rng.choice(included)))
            headings.append(self._rng.uniform(0.0, 2.0 * math.pi))
        if batched:
            self.newEpisode(scans, viewpoints, headings, [0.0] * len(scans))
        else:
            self.newEpisode(scans[0], viewpoints[0], headings[0], 0.0)

    def makeAction(self, index, heading, elevation):
        """Moves to navigableLocations[index] (0 stays), then turns by the sign of heading and elevation
        (30 degrees each), for one episode (scalars) or each of the batch (sequences)."""
        slots = self._slots
        if len(slots) == 1 and type(index) is int and type(heading) in _NUMBERS and type(elevation) in _NUMBERS:
            slot = slots[0]  # the first release's scalar call (only possible after newEpisode)
            slot[1] = slot[0].make_action(slot[1], index, heading, elevation)
            slot[2] = None
            return
        n = len(slots)
        if (type(index) is list and type(heading) is list and type(elevation) is list and len(index) == n
                and len(heading) == n and len(elevation) == n and n == self._batch_size):
            for slot, i, h, e in zip(slots, index, heading, elevation):  # the batched call with lists
                slot[1] = slot[0].make_action(slot[1], i, h, e)
                slot[2] = None
            return
        self._check_initialized('makeAction')
        if not self._slots:
            raise avln.error('MatterSim', 'makeAction', 'call newEpisode() first')
        _, (indices, headings, elevations) = self._batch_arguments('makeAction', index, heading, elevation)
        for slot, i, h, e in zip(self._slots, indices, headings, elevations):
            slot[1] = slot[0].make_action(slot[1], i, h, e)
            slot[2] = None

    def getState(self):
        """The state (first release) or the list of batchSize states (later releases)."""
        if not self._batched and self._slots:
            slot = self._slots[0]
            if slot[2] is None:
                slot[2] = slot[3].state(slot[1])
            return slot[2]
        self._check_initialized('getState')
        if not self._slots:
            raise avln.error('MatterSim', 'getState', 'call newEpisode() first')
        states = []
        for slot in self._slots:
            if slot[2] is None:
                slot[2] = slot[3].state(slot[1])
            states.append(slot[2])
        return states if self._batched else states[0]


def _scan_names(directory):
    listed = os.path.join(directory, 'scans.txt')
    if os.path.exists(listed):
        with open(listed) as f:
            return [line.strip() for line in f if line.strip()]
    suffix = '_connectivity.json'
    return sorted(f[:-len(suffix)] for f in os.listdir(directory) if f.endswith(suffix))
