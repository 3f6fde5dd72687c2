# programmer: the emulated STK500v1 programmer and Crossbow MIB510 (protocol, part, TCP and pty ports) and the robot that boots what it flashed; may include timeline, avr, fleet, firmware.
add_library(alley_programmer STATIC stk500_part.cpp stk500_protocol.cpp stk500_server.cpp stk500_pty.cpp stk500_boot.cpp)
target_include_directories(alley_programmer PUBLIC ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_programmer PUBLIC alley_avr_node)
