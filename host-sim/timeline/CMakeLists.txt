# timeline: the Node interface and the lock-step timeline that runs nodes and orders their UART lines; includes nothing of the project.
add_library(alley_timeline STATIC timeline.cpp)
target_include_directories(alley_timeline PUBLIC ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_timeline PUBLIC fmt::fmt)
