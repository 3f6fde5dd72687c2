# tools/eeprom: alley-eeprom (the EEPROM blocks of one node or of a scenario's fleet with its roster) and the EEPROM image library; may include firmware, hal, host-sim/image, scenario, provision.
# The EEPROM image library (also used by the tests) and the alley-eeprom command.
add_library(alley_eeprom_image STATIC eeprom_image.cpp eeprom_fields.cpp roster.cpp fleet.cpp)
target_include_directories(alley_eeprom_image PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(alley_eeprom_image PUBLIC alley_fw_host alley_image alley_provision nlohmann_json::nlohmann_json fmt::fmt)

add_executable(alley-eeprom main.cpp)
target_link_libraries(alley-eeprom PRIVATE alley_eeprom_image CLI11::CLI11)
alley_versioned(alley-eeprom)
