# tests/unit: GoogleTest on the host: firmware code against the host HAL, the host-sim libraries; may include hal, firmware, host-sim and tools.
# Host unit tests: firmware code compiled against the host HAL.
# Add a test: drop a *_test.cpp next to these and list it here.
add_executable(alley-unit-tests
  node_config_test.cpp
  experiment_config_test.cpp
  journal_test.cpp
  host_hal_test.cpp
  event_loop_test.cpp
  slot_clock_test.cpp
  clock_keeper_test.cpp
  node_app_test.cpp
  ir_ranger_test.cpp
  motors_test.cpp
  dead_reckoning_test.cpp
  alley_world_test.cpp
  scenario_test.cpp
  scenario_nodes_test.cpp
  fault_test.cpp
  fault_loss_test.cpp
  world_fault_test.cpp
  game_estimates_test.cpp
  game_solver_test.cpp
  game_world_test.cpp
  game_decision_test.cpp
  game_runs_test.cpp
  game_readings_test.cpp
  net_frame_test.cpp
  net_security_test.cpp
  net_messages_test.cpp
  net_flood_test.cpp
  boot_record_test.cpp
  cc2420_driver_test.cpp
  cc2420_model_test.cpp
  capture_tap_test.cpp
  attacker_test.cpp
  cc2420_ack_test.cpp
  cc2420_features_test.cpp
  cc2420_security_test.cpp
  radio_link_test.cpp
  link_rules_test.cpp
  link_secured_test.cpp
  space_time_test.cpp
  log_test.cpp
  log_text_test.cpp
  alley_lines_test.cpp
  json_text_test.cpp
  key_store_test.cpp
  frame_counter_test.cpp
  replay_guard_test.cpp
  key_file_test.cpp
)
find_package(OpenSSL REQUIRED)   # the security engine test checks against OpenSSL's own CCM and CTR
target_link_libraries(alley-unit-tests PRIVATE alley_fw_host alley_run alley_attack alley_radio alley_model GTest::gtest_main OpenSSL::Crypto)
target_compile_definitions(alley-unit-tests PRIVATE ALLEY_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ALLEY_FIRMWARE_DIR="${ALLEY_FIRMWARE_DIR}")
gtest_discover_tests(alley-unit-tests DISCOVERY_TIMEOUT 30)
