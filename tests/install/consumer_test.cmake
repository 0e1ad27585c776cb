# Installs avln from BUILD_DIR into a fresh prefix, builds examples/consumer against it and runs its
# programs: avln::graph on a small generated connectivity file, avln::planners + avln::synthetic on a
# generated world, avln::continuous on the connectivity file. Then checks that the targets other than
# avln::continuous name neither OMPL nor OctoMap, and builds the graph / planners consumers again with
# OMPL and OctoMap hidden from find_package. Invoked by ctest (test name: install.consumer).
# SANITIZE (AVLN_SANITIZE of the build): the consumers are compiled and linked with the same sanitizers,
# whose runtime the installed libraries need.
set(work "${BUILD_DIR}/test-tmp/install-consumer")
file(REMOVE_RECURSE "${work}")
file(MAKE_DIRECTORY "${work}")
include("${CMAKE_CURRENT_LIST_DIR}/run_checked.cmake")
set(consumer_flags "")
if(SANITIZE)
  set(consumer_flags "-DCMAKE_CXX_FLAGS=-fsanitize=${SANITIZE}" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=${SANITIZE}")
endif()
run_checked(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${work}/prefix")
run_checked(${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/consumer" -B "${work}/build" -G Ninja
    -DCMAKE_PREFIX_PATH=${work}/prefix -DCMAKE_BUILD_TYPE=Release ${consumer_flags})
run_checked(${CMAKE_COMMAND} --build "${work}/build")
file(WRITE "${work}/tiny_connectivity.json"
  "[{\"image_id\":\"a\",\"pose\":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1],\"included\":true,\"height\":1.5,\"unobstructed\":[false,true,false]},"
  "{\"image_id\":\"b\",\"pose\":[1,0,0,3,0,1,0,0,0,0,1,0,0,0,0,1],\"included\":true,\"height\":1.5,\"unobstructed\":[true,false,true]},"
  "{\"image_id\":\"c\",\"pose\":[1,0,0,3,0,1,0,4,0,0,1,0,0,0,0,1],\"included\":true,\"height\":1.5,\"unobstructed\":[false,true,false]}]")
run_checked("${work}/build/consumer" "${work}/tiny_connectivity.json")
if(NOT last_output MATCHES "tiny: 3 nodes, 2 edges" OR NOT last_output MATCHES "d\\(first, last node\\) = 7.000000 m over 3 viewpoints")
  message(FATAL_ERROR "unexpected consumer output: ${last_output}")
endif()
message(STATUS "consumer output: ${last_output}")

run_checked("${work}/build/consumer_continuous" "${work}/tiny_connectivity.json")
if(NOT last_output MATCHES "continuous: solved 1")
  message(FATAL_ERROR "unexpected consumer_continuous output: ${last_output}")
endif()
file(MAKE_DIRECTORY "${work}/world")
run_checked("${work}/build/consumer_planners" "${work}/world")
if(NOT last_output MATCHES "synthetic: 2 scans, 10 routes sampled")
  message(FATAL_ERROR "unexpected consumer_planners output: ${last_output}")
endif()

# Only avln::continuous may bring OMPL or OctoMap.
file(GLOB main_exports "${work}/prefix/lib*/cmake/avln/avlnTargets*.cmake")
foreach(export IN LISTS main_exports)
  file(READ "${export}" text)
  if(text MATCHES "ompl::|OMPL_|octomap|octomath")
    message(FATAL_ERROR "${export} names OMPL or OctoMap")
  endif()
endforeach()
run_checked(${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/consumer" -B "${work}/build-plain" -G Ninja
    -DCMAKE_PREFIX_PATH=${work}/prefix -DCMAKE_BUILD_TYPE=Release -DAVLN_CONSUMER_CONTINUOUS=OFF ${consumer_flags}
    -DCMAKE_DISABLE_FIND_PACKAGE_ompl=ON -DCMAKE_DISABLE_FIND_PACKAGE_octomap=ON)
run_checked(${CMAKE_COMMAND} --build "${work}/build-plain")
file(REMOVE_RECURSE "${work}/world")
file(MAKE_DIRECTORY "${work}/world")
run_checked("${work}/build-plain/consumer_planners" "${work}/world")
if(NOT last_output MATCHES "synthetic: 2 scans, 10 routes sampled")
  message(FATAL_ERROR "unexpected consumer_planners output without OMPL: ${last_output}")
endif()
