# src/: the core, the controller, the episode and campaign engine, the command line.
add_subdirectory(core)
add_subdirectory(control)
add_subdirectory(engine)
add_subdirectory(cli)
