# attack: an attacker's radio in the medium ([[attacker]]: forge, replay, modify in flight, jam); may include radio, scenario, json, firmware.
add_library(alley_attack STATIC attacker.cpp forge.cpp)
target_include_directories(alley_attack PUBLIC ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_attack PUBLIC alley_radio alley_scenario alley_fw_host alley_json fmt::fmt)
