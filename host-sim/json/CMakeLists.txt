# json: the JSON files the host programs write (their layout, their rounded numbers) over nlohmann-json; includes nothing of the project.
add_library(alley_json STATIC json_text.cpp)
target_include_directories(alley_json PUBLIC ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_json PUBLIC nlohmann_json::nlohmann_json fmt::fmt)
