# tests: every test CTest runs; may include anything.
include(GoogleTest)
add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(flash)
add_subdirectory(check)
