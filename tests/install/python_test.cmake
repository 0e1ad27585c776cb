# Installs avln from BUILD_DIR into a fresh prefix and imports the installed `avln` and `MatterSim` from
# <prefix>/PYTHON_DIR with a Python that sees neither the build tree nor the sources: the modules must
# load from the prefix, their extension must find the prefix's avln libraries (RPATH), and one MatterSim
# episode must run on a small connectivity file. Invoked by ctest (test name: install.python).
# PYTHON_PRELOAD (an ASan build): the sanitizer runtime, preloaded into the interpreter alone.
set(work "${BUILD_DIR}/test-tmp/install-python")
file(REMOVE_RECURSE "${work}")
file(MAKE_DIRECTORY "${work}/connectivity")
include("${CMAKE_CURRENT_LIST_DIR}/run_checked.cmake")
run_checked(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${work}/prefix")
file(WRITE "${work}/connectivity/tiny_connectivity.json"
  "[{\"image_id\":\"a\",\"pose\":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1],\"included\":true,\"height\":1.5,\"unobstructed\":[false,true,false]},"
  "{\"image_id\":\"b\",\"pose\":[1,0,0,0,0,1,0,3,0,0,1,0,0,0,0,1],\"included\":true,\"height\":1.5,\"unobstructed\":[true,false,true]},"
  "{\"image_id\":\"c\",\"pose\":[1,0,0,4,0,1,0,3,0,0,1,0,0,0,0,1],\"included\":true,\"height\":1.5,\"unobstructed\":[false,true,false]}]")
file(WRITE "${work}/check.py" [=[
import math, os, sys
import avln, MatterSim
prefix = os.path.realpath(sys.argv[1])
for module in (avln, avln._avln, MatterSim):
    assert os.path.realpath(module.__file__).startswith(prefix), module.__file__
with open('/proc/self/maps') as f:
    libs = {line.split()[-1] for line in f if 'libavln_graph' in line}
assert libs and all(os.path.realpath(lib).startswith(prefix) for lib in libs), libs
sim = MatterSim.Simulator()
sim.setNavGraphPath(os.path.join(sys.argv[2], 'connectivity'))
sim.setDiscretizedViewingAngles(True)
sim.setCameraResolution(640, 480)
sim.setCameraVFOV(math.radians(60))
sim.init()
sim.newEpisode('tiny', 'a', 0.0, 0.0)
state = sim.getState()
assert [loc.viewpointId for loc in state.navigableLocations] == ['a', 'b'], state.navigableLocations
sim.makeAction(1, 0, 0)
scans = avln.load_scans(os.path.join(sys.argv[2], 'connectivity'))
print('installed python: at %s, d(a, c) = %.1f m' % (sim.getState().location.viewpointId,
                                                    scans.paths('tiny').distance('a', 'c')))
]=])
# Only the prefix's folder on the path (no build tree, no sources).
set(preload "")
if(PYTHON_PRELOAD)
  set(preload "LD_PRELOAD=${PYTHON_PRELOAD}" "ASAN_OPTIONS=halt_on_error=1:detect_leaks=0:exitcode=23")
endif()
run_checked(${CMAKE_COMMAND} -E env "PYTHONPATH=${work}/prefix/${PYTHON_DIR}" ${preload} --unset=PYTHONHOME
            ${PYTHON} "${work}/check.py" "${work}/prefix" "${work}")
if(NOT last_output MATCHES "installed python: at b, d\\(a, c\\) = 7.0 m")
  message(FATAL_ERROR "unexpected output: ${last_output}")
endif()
message(STATUS "${last_output}")
