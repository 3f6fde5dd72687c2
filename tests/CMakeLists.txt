# tests: every test CTest runs; may include hal, firmware, host-sim and tools.
include(GoogleTest)
add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(flash)
add_subdirectory(check)
add_subdirectory(stack)
add_subdirectory(fuzz)

# Probe images (tests/probes, built by the probes-avr project into ALLEY_PROBES_DIR):
# alley_probe_test(NAME SECONDS IMAGE... [-- ALLEY-SIM-ARGS]) boots node i on IMAGE i and passes
# when every probe node prints PASS lines and DONE, and none FAIL.
function(alley_probe_test name seconds)
  set(args)
  set(images ON)
  foreach(a ${ARGN})
    if(a STREQUAL "--")
      set(images OFF)
      list(APPEND args --)
    elseif(images)
      list(APPEND args ${ALLEY_PROBES_DIR}/${a}.elf)
    else()
      list(APPEND args ${a})
    endif()
  endforeach()
  add_test(NAME probe.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/probes/run_probe.sh
           $<TARGET_FILE:alley-sim> ${CMAKE_CURRENT_BINARY_DIR}/probe-${name} ${seconds} ${args})
  set_tests_properties(probe.${name} PROPERTIES LABELS "integration;probe" TIMEOUT 120)
endfunction()
alley_probe_test(hello 1 probe-hello)
alley_probe_test(cca_pin 2 probe-cca-pin probe-cca-jammer -- --spacing 1)
alley_probe_test(autoack 1 probe-autoack probe-autoack-responder)
alley_probe_test(security 1 probe-security probe-security-rx)
add_test(NAME probe.security-tshark COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/probes/security_tshark.sh
         $<TARGET_FILE:alley-sim> ${ALLEY_PROBES_DIR} ${CMAKE_CURRENT_BINARY_DIR}/probe-security-tshark)
set_tests_properties(probe.security-tshark PROPERTIES LABELS "integration;probe" TIMEOUT 120)
alley_probe_test(addr_filter 2 probe-addr-filter probe-addr-filter-sender)
alley_probe_test(watchdog 1 probe-watchdog)
alley_probe_test(sfd-capture 1 probe-sfd-tx probe-sfd-rx)
alley_probe_test(timer0-async 1 probe-timer0-async)
add_test(NAME probe.bad-code COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/bad_code_test.sh
         $<TARGET_FILE:alley-sim> ${ALLEY_PROBES_DIR} ${CMAKE_CURRENT_BINARY_DIR}/probe-bad-code)
set_tests_properties(probe.bad-code PROPERTIES LABELS "integration;probe" TIMEOUT 120)
alley_probe_test(watchdog-wdton 1 probe-watchdog-wdton)
alley_probe_test(timer-hold 1 probe-timer-hold)
# The bench probe (one broadcast a second, receiver always on) on two nodes: frames sent and heard.
alley_probe_test(bench 6.5 probe-bench probe-bench)
# The MicaZ LED records of the bench probes (node-ID.leds.csv, summary.json counts), and none for our robots.
add_test(NAME probe.leds COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/probes/leds_test.py $<TARGET_FILE:alley-sim>
         ${ALLEY_PROBES_DIR}/probe-bench.elf ${CMAKE_CURRENT_BINARY_DIR}/probe-leds)
set_tests_properties(probe.leds PROPERTIES LABELS "integration;probe" TIMEOUT 300)
