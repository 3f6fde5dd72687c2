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
             eeprom_tool_dump_round_trip programmer_serves_sessions_until_sigusr1_then_boots
             monitor_on_the_flashed_robot)
  add_test(NAME flash.e2e.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/flash_e2e_test.py ${CMAKE_BINARY_DIR}
                   FlashE2E.test_${case})
  set_tests_properties(flash.e2e.${case} PROPERTIES LABELS "flash;integration" TIMEOUT 120)
endforeach()

foreach(case RosterErrors.test_every_roster_error_is_refused_before_anything_is_written
             RosterErrors.test_dry_run_checks_the_images_and_runs_no_avrdude
             FleetBatch.test_fleet_flashed_table_manifest_and_each_robot_reads_back_as_its_node
             FleetBatch.test_resume_redoes_only_the_failed_robot
             FleetBatch.test_verify_only_says_which_robot_and_catches_a_swap
             FleetKeys.test_the_key_block_is_flashed_verified_and_never_printed
             EmitAndBoot.test_testbed_emitted_images_play_the_simulated_run
             EmitAndBoot.test_1v1_emitted_images_play_the_simulated_run
             EmitAndBoot.test_3v3_emitted_images_play_the_simulated_run
             PtyFleet.test_stk500v1_fleet_read_back_plays_the_simulated_run
             PtyFleet.test_mib510_fleet_read_back_plays_the_simulated_run
             PtyFleet.test_monitor_after_flashing_shows_the_robot_booting
             Ports.test_ports_lists_usb_serial_adapters_like_pio_device_list
             Ports.test_port_auto_picks_the_only_port_and_refuses_several)
  string(REGEX REPLACE "^[A-Za-z]+\\.test_" "" short ${case})
  add_test(NAME flash.fleet.${short}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fleet_test.py ${CMAKE_BINARY_DIR} ${case})
  set_tests_properties(flash.fleet.${short} PROPERTIES LABELS "flash;integration" TIMEOUT 300)
endforeach()

foreach(case monitor_on_a_simulated_robot monitor_sends_piped_stdin_to_the_robot avr_gdb_batch_hits_a_breakpoint_and_reads_the_config vcd_trace_of_pins)
  add_test(NAME debug.e2e.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/flash_e2e_test.py ${CMAKE_BINARY_DIR}
                   SimDebug.test_${case})
  set_tests_properties(debug.e2e.${case} PROPERTIES LABELS "debug;integration" TIMEOUT 120)
endforeach()

add_test(NAME flash.eeprom_tool COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/eeprom_tool_test.py ${CMAKE_BINARY_DIR})
set_tests_properties(flash.eeprom_tool PROPERTIES LABELS flash TIMEOUT 120)
# The programmer on a pseudo-terminal (a USB serial adapter, the MIB510's port) with the real avrdude.
foreach(case stk500v1_on_a_pty mib510_on_a_pty mib510_on_tcp the_wrong_programmer_type_is_not_answered_and_the_next_session_is
             avrdude_killed_mid_way_then_the_next_session_is_served the_robot_runs_until_sigterm_and_hears_the_pty)
  add_test(NAME flash.pty.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/pty_test.py ${CMAKE_BINARY_DIR} PtyE2E.test_${case})
  set_tests_properties(flash.pty.${case} PROPERTIES LABELS "flash;integration" TIMEOUT 120)
endforeach()
