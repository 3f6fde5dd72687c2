# image: firmware and EEPROM image files (Intel HEX today); includes nothing of the project.
add_library(alley_image STATIC intel_hex.cpp)
target_include_directories(alley_image PUBLIC ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_image PUBLIC fmt::fmt)
