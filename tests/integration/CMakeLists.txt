# tests/integration: the real AVR images under simavr, alley-sim end to end, the compares with the model; may include hal, firmware, host-sim and tools.
# Integration tests: the real AVR firmware images under simavr (host-sim libraries).
add_executable(alley-integration-tests boot_test.cpp native_test.cpp native_alley_test.cpp radio_test.cpp clock_test.cpp
               game_avr_decisions_test.cpp firmware_image_test.cpp avr_reset_test.cpp micaz_leds_test.cpp
               shared_flash_test.cpp)
target_link_libraries(alley-integration-tests PRIVATE alley_run alley_debug alley_model_avr GTest::gtest_main)
target_compile_definitions(alley-integration-tests PRIVATE ALLEY_FIRMWARE_DIR="${ALLEY_FIRMWARE_DIR}"
                           ALLEY_PROBES_DIR="${ALLEY_PROBES_DIR}")
add_dependencies(alley-integration-tests firmware-avr probes-avr)
gtest_discover_tests(alley-integration-tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration)

# The CLI end to end: same seed, same bytes; output files; clear errors.
add_test(NAME alley-sim.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/alley_sim_cli_test.sh
         $<TARGET_FILE:alley-sim> ${CMAKE_CURRENT_BINARY_DIR}/cli-test)
set_tests_properties(alley-sim.cli PROPERTIES LABELS integration)

# Every JSON file written parses and gives back the user's text: a scenario name and an image
# path with quotes, backslashes, control characters and non-ASCII (summary.json, alley-model's).
add_test(NAME json.escaping
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/json_escaping_test.py --sim $<TARGET_FILE:alley-sim>
                 --model $<TARGET_FILE:alley-model> --scenario ${CMAKE_SOURCE_DIR}/scenarios/1v1.toml
                 --firmware-dir ${ALLEY_FIRMWARE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/json-escaping)
set_tests_properties(json.escaping PROPERTIES LABELS integration TIMEOUT 120)

# alley-model's results bit for bit by seed: runs.csv and traces of many configurations hashed
# against model_golden.json (made by an earlier build), on 1 and on 3 threads.
add_test(NAME model.golden
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/model_golden_test.py $<TARGET_FILE:alley-model>
                 ${CMAKE_CURRENT_BINARY_DIR}/model-golden)
set_tests_properties(model.golden PROPERTIES LABELS integration TIMEOUT 300)

# ./alley bench model: the Monte Carlo runner's runs/s, pinned to each core, on all cores.
add_test(NAME model.bench
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/model_bench_test.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(model.bench PROPERTIES LABELS integration TIMEOUT 120)

# The radio capture read by tshark: every FCS correct, nothing malformed.
add_test(NAME alley-sim.radio-pcap COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/radio_pcap_test.sh
         $<TARGET_FILE:alley-sim> ${CMAKE_CURRENT_BINARY_DIR}/radio-pcap-test)
set_tests_properties(alley-sim.radio-pcap PROPERTIES LABELS integration SKIP_RETURN_CODE 77)

# Wireshark knows alley (tools/wireshark/alley.lua): a test-bed capture decoded, every data frame
# alley and none LwMesh, fields as uart.log says, secured frames after decryption; the --pcap-tap
# capture's channel, RSS and LQI; ./alley setup --wireshark. dissector and setup test the Lua and
# the script (nosan: alley-sim's part is tested elsewhere); tap tests the C++ TAP writer.
foreach(case dissector tap setup)
  add_test(NAME wireshark.${case}
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/wireshark_test.py --sim $<TARGET_FILE:alley-sim>
                   --root ${CMAKE_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/wireshark-test ${case})
  set_tests_properties(wireshark.${case} PROPERTIES LABELS integration SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()
set_tests_properties(wireshark.dissector wireshark.setup PROPERTIES LABELS "integration;nosan")

# The key test of issue 6: the robot firmware in the simulated alley (ideal radio, noise-free
# sensors) matches alley-model's trace slot by slot at every level: one against one, and the
# test-bed (2 E vs 1 W, a queue). RANDOM runs are long collision-heavy ones (122-464 slots).
add_test(NAME robots.match-model-1v1
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/compare/alley_compare.py --sim $<TARGET_FILE:alley-sim>
                 --model $<TARGET_FILE:alley-model> --scenario ${CMAKE_SOURCE_DIR}/scenarios/1v1.toml
                 --seeds 2,3 --work ${CMAKE_CURRENT_BINARY_DIR}/robots-compare)
add_test(NAME robots.match-model-2v1
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/compare/alley_compare.py --sim $<TARGET_FILE:alley-sim>
                 --model $<TARGET_FILE:alley-model> --scenario ${CMAKE_SOURCE_DIR}/scenarios/testbed-3.toml
                 --seeds 1-3 --work ${CMAKE_CURRENT_BINARY_DIR}/robots-compare-2v1)
set_tests_properties(robots.match-model-1v1 robots.match-model-2v1 PROPERTIES LABELS integration TIMEOUT 900)
# A follower waits for its mate's decision past the decision deadline (kMateDeadlineMs): in 2v2
# TYPES seed 9, slot 6, robot 1 misses robot 2's state to a frame collision and decides at the
# 700 ms deadline, on air 15 ms later; robot 2, which senses it, waits for that decision and
# follows it as the model's robot 2 does (deciding at 700 ms it waited). The test-bed's TYPES
# seed 2, slot 20, is the same case (robots.match-model-2v1).
add_test(NAME robots.match-model-mate-deadline
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/compare/alley_compare.py --sim $<TARGET_FILE:alley-sim>
                 --model $<TARGET_FILE:alley-model> --matrix --shapes 2v2 --levels TYPES --seeds 9
                 --runners simavr -j 1 --quiet --work ${CMAKE_CURRENT_BINARY_DIR}/robots-compare-mate-deadline)
# An undecided robot sends its state twice (kSendStateAgain): in 3v3 STATE seed 8, slot 17, robots
# 1 and 2 start their states 109 us apart and robot 1 hears nothing of robot 2's; robot 2, which
# follows robot 1, waits for its decision, and robot 1 for robot 2's state. Robot 2's second state,
# 400 ms in, lets robot 1 decide at STATE as the model's robot 1 does (at the 700 ms deadline, at
# TYPES, it backed into robot 2).
add_test(NAME robots.match-model-state-again
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/compare/alley_compare.py --sim $<TARGET_FILE:alley-sim>
                 --model $<TARGET_FILE:alley-model> --matrix --shapes 3v3 --levels STATE --seeds 8
                 --runners simavr -j 1 --quiet --work ${CMAKE_CURRENT_BINARY_DIR}/robots-compare-state-again)
set_tests_properties(robots.match-model-mate-deadline robots.match-model-state-again PROPERTIES LABELS integration
                     TIMEOUT 300)

# One run's outputs: summary, trace in the model's format, pcap, UART logs; robots escape.
add_test(NAME robots.run-outputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robots_run_test.sh
         $<TARGET_FILE:alley-sim> ${CMAKE_SOURCE_DIR}/scenarios ${CMAKE_CURRENT_BINARY_DIR}/robots-run)
set_tests_properties(robots.run-outputs PROPERTIES LABELS integration TIMEOUT 300)

# Queues on both sides: 3v3 at every level (RANDOM: seed 1, 501 slots; seed 2 differs at slot
# 301, docs/compare.md). Robots hit at both ends in one slot count two collisions, as the
# model does.
add_test(NAME robots.match-model-3v3
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/compare/alley_compare.py --sim $<TARGET_FILE:alley-sim>
                 --model $<TARGET_FILE:alley-model> --scenario ${CMAKE_SOURCE_DIR}/scenarios/3v3.toml
                 --levels TYPES,STATE --seeds 1,2 --work ${CMAKE_CURRENT_BINARY_DIR}/robots-compare-3v3)
add_test(NAME robots.match-model-3v3-nocomm
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/compare/alley_compare.py --sim $<TARGET_FILE:alley-sim>
                 --model $<TARGET_FILE:alley-model> --scenario ${CMAKE_SOURCE_DIR}/scenarios/3v3.toml
                 --levels NOCOMM --seeds 1,2 --work ${CMAKE_CURRENT_BINARY_DIR}/robots-compare-3v3-nocomm)
add_test(NAME robots.match-model-3v3-random-c
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/compare/alley_compare.py --sim $<TARGET_FILE:alley-sim>
                 --model $<TARGET_FILE:alley-model> --scenario ${CMAKE_SOURCE_DIR}/scenarios/3v3.toml
                 --levels RANDOM-C --seeds 1,2 --work ${CMAKE_CURRENT_BINARY_DIR}/robots-compare-3v3-random-c)
add_test(NAME robots.match-model-3v3-random
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/compare/alley_compare.py --sim $<TARGET_FILE:alley-sim>
                 --model $<TARGET_FILE:alley-model> --scenario ${CMAKE_SOURCE_DIR}/scenarios/3v3.toml
                 --levels RANDOM --seeds 1 --work ${CMAKE_CURRENT_BINARY_DIR}/robots-compare-3v3-random)
set_tests_properties(robots.match-model-3v3 robots.match-model-3v3-nocomm robots.match-model-3v3-random-c
                     robots.match-model-3v3-random PROPERTIES LABELS integration TIMEOUT 900)

# The chain rule (docs/game-model.md): three robots meet in one slot and an opponent comes
# forward into the cell the first one left (3v1 RANDOM seed 5 slot 35, 4v1 RANDOM seed 1 slots
# 18-19); each run is capped before its first difference of another class (docs/compare.md).
foreach(chain 3v1:5 4v1:1)
  string(REPLACE ":" ";" chain_case ${chain})
  list(GET chain_case 0 chain_shape)
  list(GET chain_case 1 chain_seed)
  add_test(NAME robots.match-model-chain-${chain_shape}
           COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/compare/alley_compare.py --sim $<TARGET_FILE:alley-sim>
                   --model $<TARGET_FILE:alley-model> --scenario ${CMAKE_CURRENT_SOURCE_DIR}/chain_${chain_shape}.toml
                   --levels RANDOM --seeds ${chain_seed} -j 1 --quiet
                   --work ${CMAKE_CURRENT_BINARY_DIR}/robots-compare-chain-${chain_shape})
  set_tests_properties(robots.match-model-chain-${chain_shape} PROPERTIES LABELS integration TIMEOUT 300)
endforeach()
# A chain whose last contact lands 2.8 s into the movement phase (5v5 NOCOMM seed 4 slot 15: four
# robots back into a fifth): the slot is accounted after it (kStandMs), and the ways back still
# going then go on into the window. Native: 15 slots of ten robots in seconds.
add_test(NAME robots.match-model-chain-5v5-late.native
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/compare/alley_compare.py --sim $<TARGET_FILE:alley-sim>
                 --model $<TARGET_FILE:alley-model> --scenario ${CMAKE_CURRENT_SOURCE_DIR}/chain_5v5.toml
                 --levels NOCOMM --seeds 4 --runners native -j 1 --quiet
                 --work ${CMAKE_CURRENT_BINARY_DIR}/robots-compare-chain-5v5-native)
set_tests_properties(robots.match-model-chain-5v5-late.native PROPERTIES LABELS integration TIMEOUT 120)
# Late sensing: in 4v4 RANDOM-C seed 1, slot 15, robot 1 drives back into the window after a
# chain's last contact; every robot senses 780 ms in (kQuietSenseMs), robot 1 back at its centre,
# and robot 5 senses it at d = 2 as the model does (at the window's opening it reads 828 mm: d = 0).
# Ways back after bumps: in 3v3 RANDOM seed 2, slot 346, robot 5's way back is hit by both
# neighbours and goes on to its centre after the second (kMaxReturnBumps), so robot 6's move of
# slot 347 into the cell behind it is not stopped by its ranger. A robot heard to wait: in 3v3
# RANDOM seed 9, slot 557, robot 2 starts 160 mm off its centre, 17 mm behind robot 1, under its
# ranger's floor; its move into robot 1's cell ends at the bump, blocked at no cost as the model
# has it, since robot 1 was heard to wait. A swap heard: in 4v4 RANDOM seed 8, slot 649, two
# opponents in neighbouring cells, each heard to come at the other, are stopped by their rangers
# after 1-3 mm, a collision for both as the model's swap; in 4v4 RANDOM seed 9, slot 673, two
# opponents start touching front to front and each is heard to come at the other: the swap's
# contact is made before either moves. A move failed, heard: in 4v4 RANDOM seed 6, slot 59, a
# westbound chain backs into a collision and its last contact sends robot 1 back 2.77 s into the
# phase, a whole cell from its start cell, where robot 2 has followed it; robot 1 says so by radio
# (kMoveFailed) and robot 2 drives back at once, blocked as the model has it (the contact would
# reach it 0.42 s into the window, after the slot's accounting). Native: seconds.
foreach(late IN ITEMS late-sensing:4v4:RANDOM-C:1 return-bumps:3v3:RANDOM:2 ahead-waits:3v3:RANDOM:9
                      swap-heard:4v4:RANDOM:8 swap-touching:4v4:RANDOM:9 move-failed:4v4:RANDOM:6)
  string(REPLACE ":" ";" late_case ${late})
  list(GET late_case 0 late_name)
  list(GET late_case 1 late_shape)
  list(GET late_case 2 late_level)
  list(GET late_case 3 late_seed)
  add_test(NAME robots.match-model-${late_name}.native
           COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/compare/alley_compare.py --sim $<TARGET_FILE:alley-sim>
                   --model $<TARGET_FILE:alley-model> --matrix --shapes ${late_shape} --levels ${late_level}
                   --seeds ${late_seed} --runners native -j 1 --quiet
                   --work ${CMAKE_CURRENT_BINARY_DIR}/robots-compare-${late_name}-native)
  set_tests_properties(robots.match-model-${late_name}.native PROPERTIES LABELS integration TIMEOUT 120)
endforeach()
# Touching a robot that leaves: in 3v3 RANDOM seed 4, slot 426, robot 2 starts touching robot 1,
# which goes forward and is stopped 170 mm in; robot 2 drives once the contact opens, so robot 1's
# stop is a new contact and robot 2's move is blocked as the model has it (driving at once it
# pushed robot 1's stopped body, its odometry counted the cell, and it accounted the move ok).
add_test(NAME robots.match-model-touch-leaves.native
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/compare/alley_compare.py --sim $<TARGET_FILE:alley-sim>
                 --model $<TARGET_FILE:alley-model> --matrix --shapes 3v3 --levels RANDOM --seeds 4
                 --runners native -j 1 --quiet --work ${CMAKE_CURRENT_BINARY_DIR}/robots-compare-touch-leaves-native)
set_tests_properties(robots.match-model-touch-leaves.native PROPERTIES LABELS integration TIMEOUT 120)
# Two movers into one empty cell: in 5v5 NOCOMM seed 7, slot 17, robot 1 backs from 165 mm off its
# centre into the cell robot 2 enters; robot 2 meets it after 322 mm of its own travel, and as
# every robot's state says the cell was empty, it is a collision, not the cell's occupant coming
# back. Under simavr: 10 s.
add_test(NAME robots.match-model-empty-cell
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/compare/alley_compare.py --sim $<TARGET_FILE:alley-sim>
                 --model $<TARGET_FILE:alley-model> --matrix --shapes 5v5 --levels NOCOMM --seeds 7
                 --runners simavr -j 1 --quiet --work ${CMAKE_CURRENT_BINARY_DIR}/robots-compare-empty-cell)
set_tests_properties(robots.match-model-empty-cell PROPERTIES LABELS integration TIMEOUT 300)

# ./alley compare --matrix: CI keeps 2v2 and 3v1 at NOCOMM and STATE, simavr and native (8 cases).
add_test(NAME compare.matrix COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_matrix_test.sh
         $<TARGET_FILE:alley-sim> $<TARGET_FILE:alley-model> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/compare-matrix)
set_tests_properties(compare.matrix PROPERTIES LABELS integration TIMEOUT 600)

# With noise and loss: ./alley compare --stat runs and reports per level (a few seeds in CI).
add_test(NAME robots.stat-compare
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stat_compare_test.sh $<TARGET_FILE:alley-sim>
                 $<TARGET_FILE:alley-model> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/stat-compare)
set_tests_properties(robots.stat-compare PROPERTIES LABELS integration TIMEOUT 600)

# Issue 7: the same firmware native (host HAL) and under simavr in the same alley (ideal radio,
# noise-free sensors) give the same trace slot by slot: every node native, and a mixed fleet
# (every other robot and the assistance node native). 1v1 and 2v1 (the test-bed) at every level
# with both fleets; 3v3 at every level.
set(native_compare python3 ${CMAKE_SOURCE_DIR}/tools/compare/native_compare.py --sim $<TARGET_FILE:alley-sim>
    --quiet-diff)
add_test(NAME native.match-simavr-1v1
         COMMAND ${native_compare} --scenario ${CMAKE_SOURCE_DIR}/scenarios/1v1.toml --seeds 2
                 --work ${CMAKE_CURRENT_BINARY_DIR}/native-1v1)
add_test(NAME native.match-simavr-2v1
         COMMAND ${native_compare} --scenario ${CMAKE_SOURCE_DIR}/scenarios/testbed-3.toml
                 --seeds 1 --work ${CMAKE_CURRENT_BINARY_DIR}/native-2v1)
add_test(NAME native.match-simavr-3v3
         COMMAND ${native_compare} --scenario ${CMAKE_SOURCE_DIR}/scenarios/3v3.toml
                 --levels RANDOM-C,NOCOMM,TYPES,STATE --seeds 2 --work ${CMAKE_CURRENT_BINARY_DIR}/native-3v3)
set_tests_properties(native.match-simavr-1v1 native.match-simavr-2v1 native.match-simavr-3v3
                     PROPERTIES LABELS integration TIMEOUT 900)

# One vocabulary of robot ids (issue 18): a run with ids 7 (W), 3, 12 (E), W listed first, names
# them so and in that order in every file; alley-model --ids writes the same trace.csv.
add_test(NAME ids.cross-check
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/ids_cross_check_test.py --sim $<TARGET_FILE:alley-sim>
                 --model $<TARGET_FILE:alley-model> --plot $<TARGET_FILE:alley-plot> --root ${CMAKE_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/ids-cross-check)
set_tests_properties(ids.cross-check PROPERTIES LABELS integration TIMEOUT 120)

# ./alley sweep: plan, local runs, merged tables; the same jobs through GNU parallel.
add_test(NAME sweep.local-and-parallel
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:alley-sim>
                 ${CMAKE_SOURCE_DIR}/tools/sweep/alley_sweep.py ${CMAKE_SOURCE_DIR}/scenarios/1v1.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/sweep-test)
set_tests_properties(sweep.local-and-parallel PROPERTIES LABELS integration TIMEOUT 300)
# ./alley sweep --slurm --submit on a one-node Slurm cluster the test starts (munged, slurmctld,
# slurmd in a temporary directory) and stops: the merge job's tables equal a local sweep's.
add_test(NAME sweep.slurm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_slurm_test.sh $<TARGET_FILE:alley-sim>
                 ${CMAKE_SOURCE_DIR}/tools/sweep/alley_sweep.py ${CMAKE_SOURCE_DIR}/scenarios/1v1.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/sweep-slurm)
set_tests_properties(sweep.slurm PROPERTIES LABELS "integration;nosan" TIMEOUT 300)
# The [sweep] table (scenario or --sweep FILE) plans the flags' jobs; bad entries exit 2 naming
# the file and the key; alley-sim --check reads the grid.
add_test(NAME sweep.table
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_table_test.sh $<TARGET_FILE:alley-sim>
                 ${CMAKE_SOURCE_DIR}/tools/sweep/alley_sweep.py ${CMAKE_SOURCE_DIR}/scenarios/1v1.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/sweep-table)
set_tests_properties(sweep.table PROPERTIES LABELS integration TIMEOUT 120)
# The progress line they share (tools/common/progress.py): terminal, log, ETA, --quiet, threads.
add_test(NAME tools.progress COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/progress_test.py ${CMAKE_SOURCE_DIR})
set_tests_properties(tools.progress PROPERTIES LABELS check)
# compare and compare-native -j 2 print -j 1's lines, with N/M progress and ETA on stderr.
add_test(NAME compare.jobs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_jobs_test.sh $<TARGET_FILE:alley-sim>
                 $<TARGET_FILE:alley-model> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/compare-jobs)
set_tests_properties(compare.jobs PROPERTIES LABELS integration TIMEOUT 300)

# Per-node images and EEPROM: the test-bed from the Intel HEX images as from the ELFs, byte for
# byte; --eeprom as HEX, raw and ELF; --dump-eeprom booted back; bad images and ids exit 2.
add_test(NAME alley-sim.images COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/alley_sim_images_test.sh
         $<TARGET_FILE:alley-sim> $<TARGET_FILE:alley-eeprom> ${ALLEY_FIRMWARE_DIR} ${CMAKE_SOURCE_DIR}
         ${CMAKE_CURRENT_BINARY_DIR}/images-test)
set_tests_properties(alley-sim.images PROPERTIES LABELS integration TIMEOUT 300)
# One error discipline: each program's --help lists its exit codes, a usage error (unknown
# option, NaN/infinite/out-of-range number, a node that does not exist) exits 2 with a hint, an
# output that cannot be written exits 1 in one line.
foreach(prog alley-sim alley-plot alley-programmer alley-model)
  add_test(NAME cli.exit-codes.${prog} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_exit_test.sh
           $<TARGET_FILE:${prog}> ${CMAKE_CURRENT_BINARY_DIR}/cli-exit-${prog})
  set_tests_properties(cli.exit-codes.${prog} PROPERTIES LABELS "integration;cli" TIMEOUT 600)
endforeach()

# ./alley COMMAND --help for every command: its usage, exit 0, nothing built or written.
add_test(NAME alley.help-runs-nothing COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/alley_help_test.sh
         ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/alley-help)
# Alone: it checks that --help leaves the build tree's .ninja_log as it was, which a test that
# builds beside it would append to.
set_tests_properties(alley.help-runs-nothing PROPERTIES LABELS "integration;cli" TIMEOUT 600 RUN_SERIAL TRUE)
# ./alley sim with the user's --scenario and --out, the build's progress on stderr, the bash completion.
add_test(NAME alley.sim-arguments-progress-completion COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/alley_wrapper_test.sh
         ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} $<TARGET_FILE:alley-sim> ${CMAKE_CURRENT_BINARY_DIR}/alley-wrapper)
set_tests_properties(alley.sim-arguments-progress-completion PROPERTIES LABELS "integration;cli" TIMEOUT 300)
# --version of every program, tool and command: the project VERSION and the git revision.
add_test(NAME alley.version COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/alley_version_test.sh
         ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/alley-version)
set_tests_properties(alley.version PROPERTIES LABELS "integration;cli" TIMEOUT 300)
# Set-up in one dpkg-query, installing exactly the missing packages; a build tree of another
# checkout configured afresh or refused (stand-in cmake and apt-get: no host code runs).
add_test(NAME alley.setup-and-build-tree COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/alley_tree_test.sh
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/alley-tree)
set_tests_properties(alley.setup-and-build-tree PROPERTIES LABELS "check;cli" TIMEOUT 120)
# The robot's log tokens: uart.log is the text; a HEX without its ELF logs the raw tokens, which
# alley monitor --replay expands with the ELF to the same lines (log_tokens_test.sh).
add_test(NAME log.tokens COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/log_tokens_test.sh
         $<TARGET_FILE:alley-sim> ${ALLEY_FIRMWARE_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/log-tokens)
set_tests_properties(log.tokens PROPERTIES LABELS integration TIMEOUT 120)
# alley monitor on a pty pair: each line stamped at its arrival while stdout waits; stdin (pipe, file)
# to the port line by line (Python only).
foreach(case each_line_is_stamped_at_its_arrival_while_stdout_waits piped_stdin_reaches_the_port_line_by_line
             stdin_from_a_file)
  add_test(NAME monitor.pty.${case} COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/monitor_pty_test.py MonitorPty.test_${case})
  set_tests_properties(monitor.pty.${case} PROPERTIES LABELS "check;cli" TIMEOUT 120)
endforeach()

# Fault injection (issue 15): each [[fault]] kind / --fault in a scenario run, seen to happen as
# specified in the node logs, positions and summary.json; under simavr and natively.
foreach(case reset power brownout hang loss loss_reproducible crystal wheel ir bumper options errors)
  add_test(NAME faults.${case}
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/faults_test.py --sim $<TARGET_FILE:alley-sim>
                   --scenarios ${CMAKE_SOURCE_DIR}/scenarios --work ${CMAKE_CURRENT_BINARY_DIR}/faults ${case})
  add_test(NAME faults.${case}.native
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/faults_test.py --sim $<TARGET_FILE:alley-sim>
                   --scenarios ${CMAKE_SOURCE_DIR}/scenarios --work ${CMAKE_CURRENT_BINARY_DIR}/faults --native ${case})
  set_tests_properties(faults.${case} faults.${case}.native PROPERTIES LABELS integration TIMEOUT 600)
endforeach()

# The slot clock through its assistance node's faults (issue 15): testbed-3 with node 254 hung
# at 40 s, reset at 42 s, silent from 30 s; under simavr and natively.
foreach(case hang reset silent)
  add_test(NAME clock.${case}
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/clock_faults_test.py --sim $<TARGET_FILE:alley-sim>
                   --scenarios ${CMAKE_SOURCE_DIR}/scenarios --work ${CMAKE_CURRENT_BINARY_DIR}/clock ${case})
  add_test(NAME clock.${case}.native
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/clock_faults_test.py --sim $<TARGET_FILE:alley-sim>
                   --scenarios ${CMAKE_SOURCE_DIR}/scenarios --work ${CMAKE_CURRENT_BINARY_DIR}/clock --native ${case})
  set_tests_properties(clock.${case} clock.${case}.native PROPERTIES LABELS integration TIMEOUT 600)
endforeach()

# Issue 15: a robot reset mid-move (external reset early and late in the move; power off 2 s) resumes from its position
# journal in its cell and escapes; no collision caused by the reset, no position mismatch.
add_test(NAME robots.resume-after-reset
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/robot_resume_test.py --sim $<TARGET_FILE:alley-sim>
                 --scenario ${CMAKE_SOURCE_DIR}/scenarios/testbed-3.toml --work ${CMAKE_CURRENT_BINARY_DIR}/robot-resume)
add_test(NAME robots.resume-after-reset.native
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/robot_resume_test.py --sim $<TARGET_FILE:alley-sim> --native
                 --scenario ${CMAKE_SOURCE_DIR}/scenarios/testbed-3.toml --work ${CMAKE_CURRENT_BINARY_DIR}/robot-resume-native)
set_tests_properties(robots.resume-after-reset robots.resume-after-reset.native PROPERTIES LABELS integration TIMEOUT 600)

# A robot keeps its cell centre: robots 1 and 2 of 5v5 NOCOMM seed 4 stand 160 mm and 30 mm off
# their centres after slot 16 (a chain's ways back); their moves of slot 17 end at the target
# cells' centres (under simavr and native).
add_test(NAME robots.keep-centre
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/robot_centre_test.py --sim $<TARGET_FILE:alley-sim> --shape 5v5
                 --level NOCOMM --seed 4 --slots 20 --work ${CMAKE_CURRENT_BINARY_DIR}/robot-centre)
add_test(NAME robots.keep-centre.native
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/robot_centre_test.py --sim $<TARGET_FILE:alley-sim> --shape 5v5
                 --level NOCOMM --seed 4 --slots 20 --native --work ${CMAKE_CURRENT_BINARY_DIR}/robot-centre-native)
set_tests_properties(robots.keep-centre robots.keep-centre.native PROPERTIES LABELS integration TIMEOUT 120)

# Graceful degradation: a robot missing states at the deadline decides at TYPES or NOCOMM and
# logs it, once per slot; fault-free runs never do (native).
add_test(NAME robots.degrade COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robot_degrade_test.sh $<TARGET_FILE:alley-sim>
         ${CMAKE_SOURCE_DIR}/scenarios ${CMAKE_CURRENT_BINARY_DIR}/robot-degrade)
set_tests_properties(robots.degrade PROPERTIES LABELS integration TIMEOUT 300)

# The decision sent twice: the test-bed's queued robot 2 follows its head although robot 1's
# first decision frame of slot 1 is lost to it (a loss fault 1 ms wide), the trace unchanged.
add_test(NAME robots.decision-copy COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/decision_copy_test.py
         $<TARGET_FILE:alley-sim> ${CMAKE_SOURCE_DIR}/scenarios/testbed-3.toml ${CMAKE_CURRENT_BINARY_DIR}/decision-copy)
set_tests_properties(robots.decision-copy PROPERTIES LABELS integration TIMEOUT 300)

# ./alley bench's per-component size table (tools/size/size_table.py): the components of the
# robot and beacon images add up to avr-size's flash and static RAM, none left "other".
add_test(NAME size.table-matches-avr-size COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/size_table_test.sh
         ${CMAKE_SOURCE_DIR} ${ALLEY_FIRMWARE_DIR})
set_tests_properties(size.table-matches-avr-size PROPERTIES LABELS integration)

# ./alley faults --quick: the matrix runner end to end (1 fault x 1 level x 2 seeds, native); the
# report and its figure are written and its numbers are the runs' summary.json figures.
add_test(NAME faults.quick-matrix COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults_quick_test.sh
         $<TARGET_FILE:alley-sim> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/faults-quick)
set_tests_properties(faults.quick-matrix PROPERTIES LABELS integration TIMEOUT 600 SKIP_RETURN_CODE 77)

# One figure style: alley-plot's SVG and make_figures' matplotlib figures take E's and W's
# colours and the font from host-sim/report/figure_style.json; no colour literals in the figure
# scripts; a PNG is the same bytes twice and within the width rule (Debian's python3-matplotlib).
add_test(NAME figures.one-style
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/figure_style_test.py --plot $<TARGET_FILE:alley-plot>
                 --work ${CMAKE_CURRENT_BINARY_DIR}/figure-style)
set_tests_properties(figures.one-style PROPERTIES LABELS integration TIMEOUT 60)

# Issue 15: floods and state messages under loss (native runs, tools/radio_bench.py). The line
# of 30 at 20 % loss per link delivers >= 99 % of the slot messages (seeds 1-10); STATE at 30 %
# loss stays within 10 % of its lossless mean elapsed time on the test-bed and on 3v3 (30 seeds).
add_test(NAME radio.line-30-loss
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/radio_bench.py ${CMAKE_BINARY_DIR} --check-line)
foreach(case testbed-3 3v3)
  add_test(NAME radio.state-loss-${case}
           COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/radio_bench.py ${CMAKE_BINARY_DIR}
                   --check-state ${CMAKE_SOURCE_DIR}/scenarios/${case}.toml)
endforeach()
set_tests_properties(radio.line-30-loss radio.state-loss-testbed-3 radio.state-loss-3v3
                     PROPERTIES LABELS integration TIMEOUT 600)

# A robot's crystal off by 200 ppm in a whole native game: the radio model's wake-ups are met
# (a wake-up rounded a cycle short through the node's clock once left the node waiting forever).
foreach(ppm 200 -200)
  add_test(NAME faults.crystal-game.native.${ppm}
           COMMAND $<TARGET_FILE:alley-sim> --native --scenario ${CMAKE_SOURCE_DIR}/scenarios/testbed-3.toml
                   --fault kind=crystal,node=1,ppm=${ppm} -q)
  set_tests_properties(faults.crystal-game.native.${ppm} PROPERTIES LABELS integration TIMEOUT 60)
endforeach()

# [[node]] tables (issue 16): foreign MicaZ images in the medium next to the game. The
# test-bed's game with two beacon probes plays as the test-bed's, the probes' frames are in the
# pcap with a correct FCS (tshark), and the CC2420s acknowledge the probes' unicasts (AUTOACK).
add_test(NAME alley-sim.foreign-mix COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/foreign_mix_test.sh
         $<TARGET_FILE:alley-sim> ${ALLEY_PROBES_DIR}/probe-beacon.elf ${CMAKE_SOURCE_DIR}/scenarios
         ${CMAKE_CURRENT_BINARY_DIR}/foreign-mix)
set_tests_properties(alley-sim.foreign-mix PROPERTIES LABELS integration TIMEOUT 300)
# Bad [[node]] tables and files, --mcu and --frequency: exit 2 naming file, line and key, no
# output written; the game's nodes from tables play the same game; a node on another CPU clock runs at it.
add_test(NAME alley-sim.nodes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/alley_sim_nodes_test.sh
         $<TARGET_FILE:alley-sim> ${ALLEY_PROBES_DIR}/probe-beacon.elf ${CMAKE_SOURCE_DIR}/scenarios
         ${CMAKE_CURRENT_BINARY_DIR}/nodes-test ${ALLEY_FIRMWARE_DIR})
set_tests_properties(alley-sim.nodes PROPERTIES LABELS integration TIMEOUT 300)
# docs/foreign-firmware.md: every sh block runs as written (a folder linking build/ and scenarios/).
add_test(NAME docs.foreign-firmware COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/foreign_firmware_doc_test.sh
         ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/foreign-firmware-doc)
set_tests_properties(docs.foreign-firmware PROPERTIES LABELS integration TIMEOUT 300)

# An attacker in the simulator ([[attacker]], scenarios/attack-*.toml): with security off each
# attack acts and its effect shows; jammed fleets finish; bad tables exit 2. With security on
# (--keys) forging, replay and modification leave the trace as it is and jammed fleets finish.
# On the test-bed and on 3v3.
foreach(case forge replay-fast replay-late replay-reboot modify jam-constant jam-reactive jam-3v3 jam-forever bad-tables
        secure-forge secure-replay secure-replay-late secure-replay-reboot secure-modify
        secure-jam-constant secure-jam-reactive secure-jam-3v3
        forge-3v3 replay-3v3 modify-3v3 secure-forge-3v3 secure-replay-3v3 secure-modify-3v3)
  add_test(NAME attack.${case}
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/attack_test.py --sim $<TARGET_FILE:alley-sim>
                   --scenarios ${CMAKE_SOURCE_DIR}/scenarios --work ${CMAKE_CURRENT_BINARY_DIR}/attack ${case})
  set_tests_properties(attack.${case} PROPERTIES LABELS integration TIMEOUT 600)
endforeach()
# The same attacks on native nodes (the firmware built for the host).
foreach(case forge replay-late replay-reboot modify jam-constant jam-reactive)
  add_test(NAME attack.${case}.native
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/attack_test.py --sim $<TARGET_FILE:alley-sim>
                   --scenarios ${CMAKE_SOURCE_DIR}/scenarios --work ${CMAKE_CURRENT_BINARY_DIR}/attack --native ${case})
  set_tests_properties(attack.${case}.native PROPERTIES LABELS integration TIMEOUT 600)
endforeach()
# Security on (alley-sim --keys, level 5) against off, under simavr: the same slot-by-slot
# trace, every frame on air secured, no frame dropped (tests/integration/secured_run_test.py).
foreach(sc testbed-3 3v3)
  add_test(NAME secured.${sc} COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/secured_run_test.py $<TARGET_FILE:alley-sim>
           ${CMAKE_SOURCE_DIR}/scenarios/${sc}.toml ${CMAKE_CURRENT_BINARY_DIR}/secured-${sc} 5 --same-trace)
  set_tests_properties(secured.${sc} PROPERTIES LABELS "integration;security" TIMEOUT 600)
endforeach()
# Level 1 (MIC-32, the message in the clear) on the test-bed: every frame secured at level 1, no
# drops, every robot escapes. Not the same trace: the engine's shorter CCM time moves two robots'
# state messages onto each other in slot 6, the repeats come after the decision deadline and two
# robots escape a slot later (docs/security.md, "Cost").
add_test(NAME secured.testbed-3.level1 COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/secured_run_test.py
         $<TARGET_FILE:alley-sim> ${CMAKE_SOURCE_DIR}/scenarios/testbed-3.toml ${CMAKE_CURRENT_BINARY_DIR}/secured-l1 1)
set_tests_properties(secured.testbed-3.level1 PROPERTIES LABELS "integration;security" TIMEOUT 600)
# The fleet key never reaches an output file, the console or a dump tool; EEPROM dumps hold it, 0600.
add_test(NAME keys.never-printed
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/key_secrecy_test.py $<TARGET_FILE:alley-sim>
                 $<TARGET_FILE:alley-eeprom> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/key-secrecy)
set_tests_properties(keys.never-printed PROPERTIES LABELS integration TIMEOUT 300)

# tshark decrypts secured frames with the profile `alley wireshark-keys` writes (docs/security.md).
add_test(NAME security.tshark-decrypt COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tshark_decrypt_test.sh
         $<TARGET_FILE:alley-sim> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/tshark-decrypt-test)
set_tests_properties(security.tshark-decrypt PROPERTIES LABELS "integration;security" SKIP_RETURN_CODE 77 TIMEOUT 300)

# Every listening socket binds 127.0.0.1 by default: alley-sim's gdb server, alley-programmer's STK500.
add_test(NAME debug.listen-loopback
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/listen_loopback_test.py ${CMAKE_BINARY_DIR})
set_tests_properties(debug.listen-loopback PROPERTIES LABELS "debug;integration;security" TIMEOUT 120)

# ./alley bench scale over a short stretch: its rows up to 1,000 native robots, the goals, the PNG.
add_test(NAME robots.scale-bench COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scale_bench_test.sh
         ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}/tools ${CMAKE_CURRENT_BINARY_DIR}/scale-bench)
set_tests_properties(robots.scale-bench PROPERTIES LABELS integration TIMEOUT 300)

# ./alley readings (tools/figures/readings.py): the quick mode writes a well-formed table, figure
# and JSON; one committed row of docs/figures/readings.json reproduces from its command.
add_test(NAME readings.quick-and-committed-row COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readings_test.sh
         ${CMAKE_SOURCE_DIR} $<TARGET_FILE:alley-model> ${CMAKE_CURRENT_BINARY_DIR}/readings)
set_tests_properties(readings.quick-and-committed-row PROPERTIES LABELS "integration;nosan" TIMEOUT 300)

# alley-view in a real browser (headless Chromium): a fresh test-bed run's view.html loads from
# file:// without a console error, every panel drawn, the slider moves the bodies, a clicked frame
# shows its decoded fields; bad run directories exit 2 naming the file.
add_test(NAME view.chromium COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view_chromium_test.sh
         $<TARGET_FILE:alley-sim> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/view-chromium)
set_tests_properties(view.chromium PROPERTIES LABELS "integration;nosan" TIMEOUT 120 SKIP_RETURN_CODE 77)

# radio.csv, the run's radio event log, against summary.json's radio counters and radio.pcap.
add_test(NAME alley-sim.radio-log
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/radio_log_test.py $<TARGET_FILE:alley-sim>
                 ${CMAKE_SOURCE_DIR}/scenarios/testbed-3-noisy.toml ${CMAKE_CURRENT_BINARY_DIR}/radio-log)
set_tests_properties(alley-sim.radio-log PROPERTIES LABELS integration TIMEOUT 120)

# The long simavr re-runs of code paths that shorter tests also take (3v3 where 1v1 and the
# test-bed run the same code, the attacks' 3v3 copies, the matrix, -j and sweep-table runs, the
# model's 35 golden configurations): ./alley test runs them; the sanitizer run leaves them out
# (label long), to keep CI within its time.
set_property(TEST robots.match-model-3v3 robots.match-model-3v3-nocomm robots.match-model-3v3-random-c
             robots.match-model-3v3-random native.match-simavr-3v3 compare.jobs compare.matrix sweep.table
             model.golden attack.forge-3v3 attack.replay-3v3 attack.modify-3v3 attack.secure-forge-3v3
             attack.secure-replay-3v3 attack.secure-modify-3v3 attack.jam-3v3 attack.secure-jam-3v3
             APPEND PROPERTY LABELS long)
