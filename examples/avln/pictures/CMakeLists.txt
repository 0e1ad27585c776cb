# avln_pictures: the drawings of `avln draw`, `avln plot` and `avln report` (episode plans, training
# curves, the HTML report), as a static library of the avln program, not installed. SVG is written
# directly; PNG goes through cairo (opened at run time) when the build finds its headers (cmake/AvlnDependencies.cmake), and is a
# one-line error otherwise.
file(GLOB pictures_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
list(FILTER pictures_sources EXCLUDE REGEX "/png_(cairo|missing)\\.cpp$")
if(TARGET PkgConfig::cairo)
  list(APPEND pictures_sources "${CMAKE_CURRENT_SOURCE_DIR}/src/png_cairo.cpp")
else()
  list(APPEND pictures_sources "${CMAKE_CURRENT_SOURCE_DIR}/src/png_missing.cpp")
endif()
add_library(avln_pictures STATIC ${pictures_sources})
target_include_directories(avln_pictures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(avln_pictures PRIVATE ${AVLN_WARNINGS})
target_link_libraries(avln_pictures PUBLIC avln::graph avln::evaluation PRIVATE avln_internal)
if(TARGET PkgConfig::cairo)
  # Headers only: png_cairo.cpp opens libcairo.so.2 with dlopen on the first PNG.
  target_include_directories(avln_pictures PRIVATE $<TARGET_PROPERTY:PkgConfig::cairo,INTERFACE_INCLUDE_DIRECTORIES>)
  target_link_libraries(avln_pictures PRIVATE ${CMAKE_DL_LIBS})
endif()
