# tools/stack: the proven worst-case stack depth of the firmware images (stack_bound.py) and the build's check of it against the SRAM; may include firmware.
# After the firmware images are linked, the robot and beacon images' stack bound + static RAM must
# fit in the ATmega128's SRAM (ALLEY_SRAM, cmake/budget.cmake), or the build fails
# (check_stack.cmake). The test images, never flashed to robots, are not checked here.
include(${CMAKE_SOURCE_DIR}/cmake/budget.cmake)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_custom_target(stack-check ALL
  COMMAND ${CMAKE_COMMAND} -DFIRMWARE_DIR=${ALLEY_FIRMWARE_DIR} -DPYTHON=${Python3_EXECUTABLE}
          -DSRAM=${ALLEY_SRAM} -DTOOL=${CMAKE_CURRENT_SOURCE_DIR}/stack_bound.py
          -DSTAMP_DIR=${CMAKE_CURRENT_BINARY_DIR}
          "-DIMAGES=${ALLEY_FIRMWARE_DIR}/alley-robot.elf;${ALLEY_FIRMWARE_DIR}/alley-beacon.elf" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_stack.cmake
  COMMENT "Stack check of the firmware images (tools/stack)"
  VERBATIM)
add_dependencies(stack-check firmware-avr)
