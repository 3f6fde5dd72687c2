# tools/eeprom: alley-eeprom and the EEPROM image library (node and experiment blocks); may include firmware, hal, host-sim/image.
# The EEPROM configuration image: a library (also used by the emulated
# programmer and the tests) and the alley-eeprom command.
add_library(alley_eeprom_image STATIC eeprom_image.cpp)
target_include_directories(alley_eeprom_image PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(alley_eeprom_image PUBLIC alley_fw_host alley_image fmt::fmt)

add_executable(alley-eeprom main.cpp)
target_link_libraries(alley-eeprom PRIVATE alley_eeprom_image CLI11::CLI11)
