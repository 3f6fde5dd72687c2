# cli: the command-line programs alley-sim, alley-plot and alley-programmer; may include every host-sim folder.
# The programs land in build/host-sim/, where the docs and tools look for them.
set(ALLEY_CLI_DIR ${CMAKE_BINARY_DIR}/host-sim)

# The command-line discipline of every program (cli_common.hpp: exit codes, --help, finite numbers).
add_library(alley_cli_common INTERFACE)
target_include_directories(alley_cli_common INTERFACE ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_cli_common INTERFACE CLI11::CLI11)

add_executable(alley-sim alley_sim_main.cpp alley_sim_options.cpp alley_sim_checks.cpp)
target_link_libraries(alley-sim PRIVATE alley_run alley_debug alley_cli_common)
target_compile_definitions(alley-sim PRIVATE ALLEY_FIRMWARE_DIR="${ALLEY_FIRMWARE_DIR}")
add_dependencies(alley-sim firmware-avr)

# The emulated STK500v1 programmer (avrdude over loopback TCP) and the simulated robot that
# boots what it flashed.
add_executable(alley-programmer alley_programmer_main.cpp)
target_link_libraries(alley-programmer PRIVATE alley_programmer alley_fleet alley_debug alley_cli_common)
target_compile_definitions(alley-programmer PRIVATE ALLEY_FIRMWARE_DIR="${ALLEY_FIRMWARE_DIR}")

# The space-time diagram of any trace (alley-model --trace or a run's trace.csv): ./alley plot.
add_executable(alley-plot alley_plot_main.cpp)
target_link_libraries(alley-plot PRIVATE alley_report alley_cli_common)

set_target_properties(alley-sim alley-programmer alley-plot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${ALLEY_CLI_DIR})
foreach(program alley-sim alley-programmer alley-plot)
  alley_versioned(${program})
endforeach()
