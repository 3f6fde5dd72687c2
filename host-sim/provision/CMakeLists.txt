# provision: a scenario's nodes as the EEPROM they boot from (node, experiment and key blocks) and the fleet key file, shared by the simulator and alley flash; may include scenario, firmware.
add_library(alley_provision STATIC node_eeprom.cpp key_file.cpp)
target_include_directories(alley_provision PUBLIC ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_provision PUBLIC alley_scenario alley_fw_host fmt::fmt)
