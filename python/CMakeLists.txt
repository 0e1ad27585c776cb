# Python bindings (docs/python.md): the package `avln` (the extension avln/_avln over the C++ layers, and
# avln/__init__.py) and the rendering-free simulator drop-in `MatterSim` (MatterSim.py), laid out in
# build/python/ so that PYTHONPATH=build/python finds both, and installed by cmake --install into
# AVLN_PYTHON_INSTALL_DIR. Included by the top-level CMakeLists.txt when Python and pybind11 are found.
set(AVLN_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
    "Where cmake --install puts the avln package and MatterSim.py (relative to the prefix)")
set(AVLN_PYTHON_DIR "${PROJECT_BINARY_DIR}/python" CACHE INTERNAL "The build tree's Python folder")

pybind11_add_module(_avln NO_EXTRAS src/module.cpp src/graph_bindings.cpp src/mattersim_bindings.cpp
                    src/evaluation_bindings.cpp src/planners_bindings.cpp)
target_compile_options(_avln PRIVATE ${AVLN_WARNINGS})
target_link_libraries(_avln PRIVATE avln::graph avln::synthetic avln::evaluation avln::planners fmt::fmt)
# From <prefix>/<python dir>/avln back to <prefix>/<libdir>.
file(RELATIVE_PATH to_libdir "/prefix/${AVLN_PYTHON_INSTALL_DIR}/avln" "/prefix/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(_avln PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${AVLN_PYTHON_DIR}/avln"
                                       INSTALL_RPATH "$ORIGIN/${to_libdir}")

# The pure-Python parts, copied into the build tree (a change re-runs the configure step).
set(python_sources avln/__init__.py MatterSim.py)
foreach(file IN LISTS python_sources)
  configure_file(${file} "${AVLN_PYTHON_DIR}/${file}" COPYONLY)
endforeach()

install(TARGETS _avln LIBRARY DESTINATION "${AVLN_PYTHON_INSTALL_DIR}/avln")
install(FILES avln/__init__.py DESTINATION "${AVLN_PYTHON_INSTALL_DIR}/avln")
install(FILES MatterSim.py DESTINATION "${AVLN_PYTHON_INSTALL_DIR}")
