# debug: gdb server, VCD pin traces and UART pseudo-terminals for simulated nodes; may include timeline, avr, firmware.
add_library(alley_debug STATIC node_debug.cpp gdb_bind.cpp uart_pty.cpp)
target_include_directories(alley_debug PUBLIC ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_debug PUBLIC alley_avr_node)
