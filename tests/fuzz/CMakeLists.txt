# tests/fuzz: libFuzzer harnesses of every input the nodes and tools read (clang, ./alley fuzz), their corpus replayed by CTest; may include hal, firmware, host-sim and tools.
# Each harness NAME.cpp defines LLVMFuzzerTestOneInput; corpus/NAME/ holds its seed inputs and
# the crash inputs found (regressions). In the fuzz tree (-DALLEY_FUZZ=ON, clang, ./alley fuzz)
# fuzz-NAME is the libFuzzer binary; in the normal build it is linked with replay_main.cpp and
# CTest replays corpus/NAME/ through it (fuzz.replay.NAME).
set(ALLEY_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
add_custom_target(fuzz-all)

function(alley_fuzz_harness name)
  add_executable(fuzz-${name} ${name}.cpp)
  target_link_libraries(fuzz-${name} PRIVATE ${ARGN})
  add_dependencies(fuzz-all fuzz-${name})
  if(ALLEY_FUZZ)
    target_link_options(fuzz-${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(fuzz-${name} PRIVATE replay_main.cpp)
    add_test(NAME fuzz.replay.${name} COMMAND fuzz-${name} ${ALLEY_FUZZ_CORPUS}/${name})
    set_tests_properties(fuzz.replay.${name} PROPERTIES LABELS fuzz)
  endif()
endfunction()

alley_fuzz_harness(frame_rx alley_radio alley_fw_host)
alley_fuzz_harness(eeprom_blocks alley_fw_host)
alley_fuzz_harness(scenario alley_scenario)
alley_fuzz_harness(stk500 alley_programmer)
alley_fuzz_harness(ihex alley_image)
alley_fuzz_harness(cc2420_spi alley_radio)
alley_fuzz_harness(roster alley_eeprom_image)
alley_fuzz_harness(elf alley_avr_node)

if(NOT ALLEY_FUZZ)
  add_test(NAME fuzz.scenario_cli_exit_2
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenario_cli_test.sh $<TARGET_FILE:alley-sim>
                   ${ALLEY_FUZZ_CORPUS}/scenario ${CMAKE_SOURCE_DIR}/scenarios)
  set_tests_properties(fuzz.scenario_cli_exit_2 PROPERTIES LABELS fuzz)
endif()
