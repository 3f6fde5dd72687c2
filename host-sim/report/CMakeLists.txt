# report: what a run writes: the UART logs, the space-time and positions diagrams, the summary and the trace; may include world, scenario, json, firmware.
add_library(alley_report STATIC space_time.cpp svg.cpp summary.cpp uart_logs.cpp led_trace.cpp)
target_include_directories(alley_report PUBLIC ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_report PUBLIC alley_world alley_scenario alley_json fmt::fmt)
