# tools/model: alley-model, the Monte Carlo runner of the game model, and the decision's AVR bench; may include firmware, hal, host-sim.
# alley-model: the Monte Carlo runner of the game model (firmware/game, host build).
add_library(alley_model STATIC monte_carlo.cpp memo_decision.cpp)
target_include_directories(alley_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(alley_model PUBLIC alley_fw_host Threads::Threads)
target_compile_options(alley_model PRIVATE -O2)

add_executable(alley-model main.cpp)
target_link_libraries(alley-model PRIVATE alley_model alley_cli_common alley_json fmt::fmt)

# The AVR build of the decision under simavr (host-sim's AvrNode): equality with the host
# build and its CPU cycles.
add_library(alley_model_avr STATIC avr_decisions.cpp)
target_include_directories(alley_model_avr PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(alley_model_avr PUBLIC alley_avr_node alley_fw_host)

add_executable(alley-game-avr-bench avr_bench_main.cpp)
target_link_libraries(alley-game-avr-bench PRIVATE alley_model_avr alley_model fmt::fmt)
add_dependencies(alley-game-avr-bench firmware-avr)
alley_versioned(alley-model)
