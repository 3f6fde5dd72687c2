# Integration tests: the real AVR firmware images under simavr (host-sim's alley_sim library).
add_executable(alley-integration-tests boot_test.cpp native_test.cpp native_alley_test.cpp radio_test.cpp
               game_avr_decisions_test.cpp)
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

# Issue 7: the same firmware native (host HAL) and under simavr in the same alley (ideal radio,
# noise-free sensors) give the same trace slot by slot: every node native, and a mixed fleet
# (every other robot and the assistance node native). 1v1 and 2v1 (the test-bed) at every level;
# 3v3 at the cases that match today: elsewhere the firmware's outcome hangs on milliseconds
# (decision frames colliding on air, the collision/blocked threshold), docs/native.md.
set(native_compare python3 ${CMAKE_SOURCE_DIR}/tools/compare/native_compare.py --sim $<TARGET_FILE:alley-sim>
    --quiet-diff)
add_test(NAME native.match-simavr-1v1
         COMMAND ${native_compare} --scenario ${CMAKE_SOURCE_DIR}/scenarios/1v1.toml --seeds 2
                 --work ${CMAKE_CURRENT_BINARY_DIR}/native-1v1)
add_test(NAME native.match-simavr-2v1
         COMMAND ${native_compare} --scenario ${CMAKE_SOURCE_DIR}/scenarios/testbed-3.toml
                 --levels RANDOM-C,NOCOMM,TYPES,STATE --seeds 1 --work ${CMAKE_CURRENT_BINARY_DIR}/native-2v1)
add_test(NAME native.match-simavr-3v3-native
         COMMAND ${native_compare} --scenario ${CMAKE_SOURCE_DIR}/scenarios/3v3.toml --fleets native
                 --levels RANDOM-C,NOCOMM --seeds 4 --slots 60 --work ${CMAKE_CURRENT_BINARY_DIR}/native-3v3)
add_test(NAME native.match-simavr-3v3-mixed
         COMMAND ${native_compare} --scenario ${CMAKE_SOURCE_DIR}/scenarios/3v3.toml --fleets mixed
                 --levels TYPES --seeds 2 --slots 60 --work ${CMAKE_CURRENT_BINARY_DIR}/native-3v3-mixed)
add_test(NAME native.match-simavr-3v3-radio-levels
         COMMAND ${native_compare} --scenario ${CMAKE_SOURCE_DIR}/scenarios/3v3.toml
                 --levels TYPES,STATE --seeds 5 --slots 60 --work ${CMAKE_CURRENT_BINARY_DIR}/native-3v3-types)
set_tests_properties(native.match-simavr-1v1 native.match-simavr-2v1 native.match-simavr-3v3-native
                     native.match-simavr-3v3-mixed native.match-simavr-3v3-radio-levels
                     PROPERTIES LABELS integration TIMEOUT 900)

# ./alley sweep: plan, local runs, merged tables; the same jobs through GNU parallel.
add_test(NAME sweep.local-and-parallel
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:alley-sim>
                 ${CMAKE_SOURCE_DIR}/tools/sweep/alley_sweep.py ${CMAKE_SOURCE_DIR}/scenarios/1v1.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/sweep-test)
set_tests_properties(sweep.local-and-parallel PROPERTIES LABELS integration TIMEOUT 300)
