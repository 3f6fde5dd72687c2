# fleet: nodes built from setups (simavr or native) on one timeline, their radios placed in one medium; may include timeline, avr, native, radio, firmware.
add_library(alley_fleet STATIC simulation.cpp radio_world.cpp)
target_include_directories(alley_fleet PUBLIC ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_fleet PUBLIC alley_avr_node alley_native_node nlohmann_json::nlohmann_json)
