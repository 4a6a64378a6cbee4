# One library target per scale (STYLE.md); the program links them all.
add_subdirectory(io)
add_subdirectory(cell)
add_subdirectory(fiber)
add_subdirectory(anatomy)
add_subdirectory(coupling)
add_subdirectory(recruitment)
add_subdirectory(mechanics)
add_subdirectory(app)
