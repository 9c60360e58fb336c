# Layers, lowest first. A folder may depend only on folders above it in this list (see DESIGN.md).
add_subdirectory(sexp)
add_subdirectory(protocol)
add_subdirectory(robot)
add_subdirectory(sim)
add_subdirectory(referee)
add_subdirectory(server)
add_subdirectory(match)
add_subdirectory(apps)
