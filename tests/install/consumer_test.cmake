# Installs avln from BUILD_DIR into a fresh prefix, builds examples/consumer against it, runs it on a
# small generated connectivity file. Invoked by ctest (test name: install.consumer).
set(work "${BUILD_DIR}/test-tmp/install-consumer")
file(REMOVE_RECURSE "${work}")
file(MAKE_DIRECTORY "${work}")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()
run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${work}/prefix")
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/consumer" -B "${work}/build" -G Ninja
    -DCMAKE_PREFIX_PATH=${work}/prefix -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build "${work}/build")
file(WRITE "${work}/tiny_connectivity.json"
  "[{\"image_id\":\"a\",\"pose\":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1],\"included\":true,\"unobstructed\":[false,true,false]},"
  "{\"image_id\":\"b\",\"pose\":[1,0,0,3,0,1,0,0,0,0,1,0,0,0,0,1],\"included\":true,\"unobstructed\":[true,false,true]},"
  "{\"image_id\":\"c\",\"pose\":[1,0,0,3,0,1,0,4,0,0,1,0,0,0,0,1],\"included\":true,\"unobstructed\":[false,true,false]}]")
run("${work}/build/consumer" "${work}/tiny_connectivity.json")
if(NOT last_output MATCHES "tiny: 3 nodes, 2 edges" OR NOT last_output MATCHES "d\\(first, last node\\) = 7.000000 m over 3 viewpoints")
  message(FATAL_ERROR "unexpected consumer output: ${last_output}")
endif()
message(STATUS "consumer output: ${last_output}")
