# tests: every test CTest runs; may include hal, firmware, host-sim and tools.
include(GoogleTest)
add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(flash)
add_subdirectory(check)
add_subdirectory(stack)
add_subdirectory(fuzz)
