# report: what a run writes: the UART logs, the space-time and positions diagrams, the summary and the trace; may include world, scenario, json, firmware.
add_library(alley_report STATIC space_time.cpp svg.cpp figure_style.cpp summary.cpp uart_logs.cpp led_trace.cpp)
target_include_directories(alley_report PUBLIC ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_report PUBLIC alley_world alley_scenario alley_json fmt::fmt)

# The one figure style (figure_style.json, also read by tools/common/figure_style.py) built in as
# a string literal; editing the JSON configures again.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/figure_style.json ALLEY_FIGURE_STYLE_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS figure_style.json)
configure_file(figure_style_json.inc.in ${CMAKE_BINARY_DIR}/generated/report/figure_style_json.inc @ONLY)
target_include_directories(alley_report PRIVATE ${CMAKE_BINARY_DIR}/generated)
