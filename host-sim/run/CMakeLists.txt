# run: one scenario end to end (fleet, world, radio, reports); may include everything above but debug, programmer, cli.
add_library(alley_run STATIC alley_run.cpp alley_setup.cpp alley_lines.cpp alley_ticks.cpp led_records.cpp node_tables.cpp radio_log.cpp)
target_include_directories(alley_run PUBLIC ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_run PUBLIC alley_fleet alley_attack alley_faults alley_world alley_scenario alley_provision alley_report)
