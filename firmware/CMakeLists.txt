# firmware: the node firmware, built for the ATmega128 and for the host from the same sources; may include hal.
# The firmware is built twice from the same sources:
#  - for the ATmega128 (this file under cmake/avr-toolchain.cmake, driven by the
#    top-level build as an ExternalProject): the .elf/.hex/.eep images;
#  - for the host (this file added by the top-level build): libraries for unit
#    tests, host tools and native nodes.
if(NOT ALLEY_HOST_BUILD)
  cmake_minimum_required(VERSION 3.20)
  project(alley_firmware C CXX)   # loads cmake/avr-toolchain.cmake, which sets ALLEY_AVR
  if(NOT ALLEY_AVR)
    message(FATAL_ERROR "configure firmware/ on its own only with -DCMAKE_TOOLCHAIN_FILE=cmake/avr-toolchain.cmake")
  endif()
endif()
include(${CMAKE_CURRENT_LIST_DIR}/sources.cmake)
list(TRANSFORM ALLEY_FW_CORE_SOURCES PREPEND ${CMAKE_CURRENT_LIST_DIR}/)
list(TRANSFORM ALLEY_FW_NET_SOURCES PREPEND ${CMAKE_CURRENT_LIST_DIR}/)
list(TRANSFORM ALLEY_FW_GAME_SOURCES PREPEND ${CMAKE_CURRENT_LIST_DIR}/)
set(ALLEY_HAL_DIR ${CMAKE_CURRENT_LIST_DIR}/../hal)

if(ALLEY_AVR)
  include(${CMAKE_CURRENT_LIST_DIR}/../cmake/budget.cmake)

  set(ALLEY_MCU atmega128)
  set(ALLEY_F_CPU 7372800UL)   # the robot board's crystal (asserted in boards/robot/board.hpp)

  set(AVR_FLAGS -mmcu=${ALLEY_MCU} -DF_CPU=${ALLEY_F_CPU})
  # simavr's avr_mcu_section.h, without the rest of the simavr host headers
  set(SIMAVR_AVR_INCLUDE /usr/include/simavr)

  add_library(alley_avr_hal STATIC ${ALLEY_HAL_DIR}/src/avr/isr.cpp)
  add_library(alley_avr_core STATIC ${ALLEY_FW_CORE_SOURCES} ${ALLEY_FW_NET_SOURCES})
  add_library(alley_avr_game STATIC ${ALLEY_FW_GAME_SOURCES})
  foreach(lib alley_avr_hal alley_avr_core alley_avr_game)
    target_include_directories(${lib} PUBLIC ${CMAKE_CURRENT_LIST_DIR} ${CMAKE_CURRENT_LIST_DIR}/boards/robot
                                             ${ALLEY_HAL_DIR}/include)
    # -mstrict-X: X only as its instructions allow (no X+offset spills): 0.6 KB less flash.
    target_compile_options(${lib} PUBLIC ${AVR_FLAGS} -Os -mcall-prologues -mstrict-X -gdwarf-2 -Wall -Wextra
      $<$<COMPILE_LANGUAGE:CXX>:-std=gnu++14 -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit>
      -ffunction-sections -fdata-sections)
    target_compile_options(${lib} PUBLIC -idirafter ${SIMAVR_AVR_INCLUDE})
    # Each object's frame sizes (.su beside the .obj), compared by the stack check (tools/stack).
    target_compile_options(${lib} PUBLIC -fstack-usage)
  endforeach()

  # alley_firmware_image(NAME SOURCES...): NAME.elf, NAME.hex, NAME.eep, size check.
  function(alley_firmware_image name)
    add_executable(${name}.elf ${ARGN})
    target_link_libraries(${name}.elf PRIVATE alley_avr_game alley_avr_core alley_avr_hal)
    # -mrelax: the linker shortens calls and jumps that reach (rcall/rjmp).
    # log_section.ld: the log text off the flash, in the ELF only (hal/include/hal/flash_string.hpp).
    set(log_ld ${CMAKE_CURRENT_LIST_DIR}/../cmake/log_section.ld)
    target_link_options(${name}.elf PRIVATE ${AVR_FLAGS} -mrelax -Wl,--gc-sections
      -Wl,--section-start=.mmcu=0x910000 -Wl,--undefined=_mmcu -Wl,-Map=${name}.map -Wl,-T,${log_ld})
    set_target_properties(${name}.elf PROPERTIES LINK_DEPENDS ${log_ld})
    add_custom_command(TARGET ${name}.elf POST_BUILD
      COMMAND ${AVR_OBJCOPY} -O ihex -R .eeprom -R .fuse -R .lock -R .signature -R .mmcu ${name}.elf ${name}.hex
      COMMAND ${AVR_OBJCOPY} -O ihex -j .eeprom --set-section-flags=.eeprom=alloc,load
              --change-section-lma .eeprom=0 --no-change-warnings ${name}.elf ${name}.eep
      COMMAND ${CMAKE_COMMAND} -DELF=${name}.elf -DAVR_SIZE=${AVR_SIZE} -DFLASH_BUDGET=${ALLEY_FLASH_BUDGET}
              -DRAM_BUDGET=${ALLEY_RAM_BUDGET} -P ${CMAKE_CURRENT_LIST_DIR}/../cmake/check_size.cmake
      BYPRODUCTS ${name}.hex ${name}.eep
      VERBATIM)
  endfunction()

  alley_firmware_image(alley-robot app/main_robot.cpp app/mmcu.c)
  alley_firmware_image(alley-beacon app/main_beacon.cpp app/mmcu.c)
  # Test image: the AVR build of game::decide() over a fixed situation list (cycles, equality).
  alley_firmware_image(alley-game-bench bench/game_decision_bench.cpp app/mmcu.c)
  # Test images for the integration tests (not flashed to robots).
  alley_firmware_image(spi-timing-probe probes/spi_timing_probe.cpp app/mmcu.c)
  alley_firmware_image(hal-probe probes/hal_probe.cpp app/mmcu.c)
  # The radio's flash and RAM, measured as differences (tools/radio_bench.py).
  foreach(variant 0 1 2)
    alley_firmware_image(radio-size-${variant} probes/radio_size_probe.cpp app/mmcu.c)
    target_compile_definitions(radio-size-${variant}.elf PRIVATE ALLEY_RADIO_PROBE=${variant})
  endforeach()
else()
  # Host build of the same firmware code, against the host HAL and host board.
  add_library(alley_fw_host STATIC ${ALLEY_FW_CORE_SOURCES} ${ALLEY_FW_NET_SOURCES} ${ALLEY_FW_GAME_SOURCES})
  target_include_directories(alley_fw_host PUBLIC ${CMAKE_CURRENT_LIST_DIR} ${CMAKE_CURRENT_LIST_DIR}/boards/host)
  target_link_libraries(alley_fw_host PUBLIC alley_hal_host)
endif()
