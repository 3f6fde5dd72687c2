# tools: the user tools (alley-model, alley-eeprom, the Python tools behind ./alley); may include firmware, hal, host-sim.
add_subdirectory(eeprom)
add_subdirectory(model)
add_subdirectory(stack)
