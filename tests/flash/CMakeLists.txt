# tests/flash: EEPROM images, the emulated STK500v1 programmer, ./alley flash with the real avrdude; may include hal, firmware, host-sim and tools.
# Flashing: EEPROM images, the emulated STK500v1 programmer, `alley flash`
# end to end with the real avrdude on loopback TCP and on a pseudo-terminal.
add_executable(alley-flash-tests eeprom_image_test.cpp stk500_protocol_test.cpp stk500_pty_test.cpp)
target_link_libraries(alley-flash-tests PRIVATE alley_eeprom_image alley_programmer GTest::gtest_main)
gtest_discover_tests(alley-flash-tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS flash)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME flash.robot_fuses COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuses_test.py)
add_test(NAME flash.tool_messages_and_roster COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/flash_tool_test.py)
foreach(case flash_and_boot_shows_the_flashed_id fuses_are_read_back_first_then_written
             dangerous_fuses_are_refused_before_touching_the_part corrupted_write_fails_verification
             corrupted_eeprom_write_fails_verification
             wrong_signature_is_a_clear_error no_target_on_the_programmer no_programmer
             bad_robot_config_is_refused_before_avrdude dry_run_prints_avrdude_commands_and_runs_nothing
             roster_batch_one_line_per_robot roster_toml roster_errors_are_reported_with_the_line
             eeprom_tool_dump_round_trip programmer_serves_sessions_until_sigusr1_then_boots
             monitor_on_the_flashed_robot)
  add_test(NAME flash.e2e.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/flash_e2e_test.py ${CMAKE_BINARY_DIR}
                   FlashE2E.test_${case})
  set_tests_properties(flash.e2e.${case} PROPERTIES LABELS "flash;integration" TIMEOUT 120)
endforeach()

foreach(case monitor_on_a_simulated_robot avr_gdb_batch_hits_a_breakpoint_and_reads_the_config vcd_trace_of_pins)
  add_test(NAME debug.e2e.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/flash_e2e_test.py ${CMAKE_BINARY_DIR}
                   SimDebug.test_${case})
  set_tests_properties(debug.e2e.${case} PROPERTIES LABELS "debug;integration" TIMEOUT 120)
endforeach()

# The programmer on a pseudo-terminal (a USB serial adapter, the MIB510's port) with the real avrdude.
foreach(case stk500v1_on_a_pty mib510_on_a_pty mib510_on_tcp the_wrong_programmer_type_is_not_answered_and_the_next_session_is
             avrdude_killed_mid_way_then_the_next_session_is_served the_robot_runs_until_sigterm_and_hears_the_pty)
  add_test(NAME flash.pty.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/pty_test.py ${CMAKE_BINARY_DIR} PtyE2E.test_${case})
  set_tests_properties(flash.pty.${case} PROPERTIES LABELS "flash;integration" TIMEOUT 120)
endforeach()
