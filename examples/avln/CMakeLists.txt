# Two executables (docs/design-notes.md): avln, which never loads libtorch, and avln-learn, the
# learned-model commands (train, run, demo) linked with avln::policy. avln hands those commands over
# to avln-learn, found next to itself (build tree and install tree alike) or in PATH.
set(avln_libraries avln::graph avln::synthetic avln::evaluation avln::planners avln_internal CLI11::CLI11)

add_subdirectory(pictures)
add_executable(avln main.cpp process_heap.cpp learned_commands.cpp graph_command.cpp routes_command.cpp baseline_command.cpp
                    eval_command.cpp synth_command.cpp observations_command.cpp draw_command.cpp plot_command.cpp
                    report_command.cpp)
target_compile_options(avln PRIVATE ${AVLN_WARNINGS})
target_link_libraries(avln PRIVATE ${avln_libraries} avln_pictures)
install(TARGETS avln RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(TARGET avln::policy)
  add_executable(avln-learn learn_main.cpp learned_commands.cpp train_command.cpp run_command.cpp demo_command.cpp
                          data_parallel_options.cpp speaker_command.cpp thread_options.cpp single_thread_blas.cpp)
  target_compile_options(avln-learn PRIVATE ${AVLN_WARNINGS})
  # Its own sgemm_ (single_thread_blas.hpp) in the dynamic symbol table, so that libtorch's calls reach it.
  target_link_options(avln-learn PRIVATE "LINKER:--dynamic-list=${CMAKE_CURRENT_SOURCE_DIR}/exported_symbols.list")
  target_link_libraries(avln-learn PRIVATE ${CMAKE_DL_LIBS})
  target_link_libraries(avln-learn PRIVATE ${avln_libraries} avln::policy)
  target_compile_definitions(avln-learn PRIVATE AVLN_WITH_POLICY)
  target_compile_definitions(avln PRIVATE AVLN_WITH_LEARN_EXECUTABLE)
  add_dependencies(avln avln-learn)
  install(TARGETS avln-learn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  # Without libtorch the demo runs inside avln, baselines only.
  target_sources(avln PRIVATE demo_command.cpp)
endif()
