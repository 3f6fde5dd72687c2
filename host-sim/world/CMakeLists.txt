# world: the physical alley (bodies, motors, IR rangers, bumpers) and its binding to the nodes' pins; may include timeline, firmware.
add_library(alley_world STATIC alley_world.cpp world_binding.cpp)
target_include_directories(alley_world PUBLIC ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_world PUBLIC alley_timeline alley_fw_host)
# The cruise's lanes and the scalar step give the same bits only with products and sums rounded
# one by one (no fused multiply-add, whatever -march a build uses).
target_compile_options(alley_world PRIVATE -ffp-contract=off)
