# The hardware-in-the-loop simulator: firmware ELFs under libsimavr.

# The CC2420 model and the radio medium: no simavr inside, so the host-HAL
# driver tests use them too.
pkg_check_modules(LIBPCAP REQUIRED IMPORTED_TARGET libpcap)
add_library(alley_radio STATIC src/cc2420_model.cpp src/medium.cpp)
target_include_directories(alley_radio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(alley_radio PUBLIC PkgConfig::LIBPCAP alley_fw_host)

add_library(alley_sim STATIC src/avr_node.cpp src/simulation.cpp src/world/alley_world.cpp
  src/world/world_binding.cpp src/scenario.cpp src/native_node.cpp src/uart_pty.cpp src/node_debug.cpp
  src/cc2420_avr.cpp src/radio_world.cpp src/cc2420_native.cpp src/alley_run.cpp
  src/space_time.cpp)
target_include_directories(alley_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(alley_sim PUBLIC PkgConfig::SIMAVR PkgConfig::LIBELF PkgConfig::TOMLPP fmt::fmt alley_fw_host
  alley_radio alley_model)

add_executable(alley-sim src/main.cpp)
target_link_libraries(alley-sim PRIVATE alley_sim CLI11::CLI11)
target_compile_definitions(alley-sim PRIVATE ALLEY_FIRMWARE_DIR="${ALLEY_FIRMWARE_DIR}")
add_dependencies(alley-sim firmware-avr)

# The emulated STK500v1 programmer (avrdude over loopback TCP) and the
# simulated robot that boots what it flashed.
add_library(alley_stk500 STATIC src/stk500_part.cpp src/stk500_protocol.cpp src/stk500_server.cpp src/stk500_boot.cpp)
target_include_directories(alley_stk500 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(alley_stk500 PUBLIC alley_sim)

add_executable(alley-programmer src/stk500_main.cpp)
target_link_libraries(alley-programmer PRIVATE alley_stk500 CLI11::CLI11)

# The space-time diagram of any trace (alley-model --trace or a run's trace.csv): ./alley plot.
add_executable(alley-plot src/plot_main.cpp)
target_link_libraries(alley-plot PRIVATE alley_sim CLI11::CLI11)
