# Integration tests: the real AVR firmware images under simavr (host-sim's alley_sim library).
add_executable(alley-integration-tests boot_test.cpp native_test.cpp radio_test.cpp game_avr_decisions_test.cpp)
target_link_libraries(alley-integration-tests PRIVATE alley_sim alley_model_avr GTest::gtest_main)
target_compile_definitions(alley-integration-tests PRIVATE ALLEY_FIRMWARE_DIR="${ALLEY_FIRMWARE_DIR}")
add_dependencies(alley-integration-tests firmware-avr)
gtest_discover_tests(alley-integration-tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration)

# The CLI end to end: same seed, same bytes; output files; clear errors.
add_test(NAME alley-sim.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/alley_sim_cli_test.sh
         $<TARGET_FILE:alley-sim> ${CMAKE_CURRENT_BINARY_DIR}/cli-test)
set_tests_properties(alley-sim.cli PROPERTIES LABELS integration)

# The radio capture read by tshark: every FCS correct, nothing malformed.
add_test(NAME alley-sim.radio-pcap COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/radio_pcap_test.sh
         $<TARGET_FILE:alley-sim> ${CMAKE_CURRENT_BINARY_DIR}/radio-pcap-test)
set_tests_properties(alley-sim.radio-pcap PROPERTIES LABELS integration SKIP_RETURN_CODE 77)

# The key test of issue 6: the robot firmware in the simulated alley (ideal radio, noise-free
# sensors) matches alley-model's trace slot by slot, one against one, at every level.
add_test(NAME robots.match-model-1v1
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/compare/alley_compare.py --sim $<TARGET_FILE:alley-sim>
                 --model $<TARGET_FILE:alley-model> --scenario ${CMAKE_SOURCE_DIR}/scenarios/1v1.toml
                 --seeds 2,5 --work ${CMAKE_CURRENT_BINARY_DIR}/robots-compare)
set_tests_properties(robots.match-model-1v1 PROPERTIES LABELS integration TIMEOUT 600)

# One run's outputs: summary, trace in the model's format, pcap, UART logs; robots escape.
add_test(NAME robots.run-outputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robots_run_test.sh
         $<TARGET_FILE:alley-sim> ${CMAKE_SOURCE_DIR}/scenarios ${CMAKE_CURRENT_BINARY_DIR}/robots-run)
set_tests_properties(robots.run-outputs PROPERTIES LABELS integration TIMEOUT 300)

# Queues too: the test-bed (2 E vs 1 W) and 3v3 at the radio levels, a few seeds.
add_test(NAME robots.match-model-queues
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/compare/alley_compare.py --sim $<TARGET_FILE:alley-sim>
                 --model $<TARGET_FILE:alley-model> --scenario ${CMAKE_SOURCE_DIR}/scenarios/testbed-3.toml
                 --scenario ${CMAKE_SOURCE_DIR}/scenarios/3v3.toml --levels TYPES,STATE --seeds 1,2
                 --work ${CMAKE_CURRENT_BINARY_DIR}/robots-compare-queues)
set_tests_properties(robots.match-model-queues PROPERTIES LABELS integration TIMEOUT 600)

# With noise and loss: ./alley compare --stat runs and reports per level (a few seeds in CI).
add_test(NAME robots.stat-compare
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stat_compare_test.sh $<TARGET_FILE:alley-sim>
                 $<TARGET_FILE:alley-model> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/stat-compare)
set_tests_properties(robots.stat-compare PROPERTIES LABELS integration TIMEOUT 600)
