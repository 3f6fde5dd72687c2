# scenario: scenario TOML files read and checked into a Scenario; may include firmware (node configuration).
add_library(alley_scenario STATIC scenario.cpp fault.cpp node_table.cpp attacker_table.cpp)
target_include_directories(alley_scenario PUBLIC ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_scenario PUBLIC toml11::toml11 alley_fw_host fmt::fmt)
