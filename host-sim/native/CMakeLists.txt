# native: the firmware built for the host HAL as a node, with its CC2420 model; may include timeline, radio, firmware, hal.
add_library(alley_native_node STATIC native_node.cpp cc2420_native.cpp)
target_include_directories(alley_native_node PUBLIC ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_native_node PUBLIC alley_timeline alley_radio alley_fw_host)
