# tests/check: the checks' own tests: violations planted in a temporary copy of the tree; may include hal, firmware, host-sim and tools.
# Each test copies the tracked tree into a temporary folder and runs tools/check/ there (layering_test.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(layering_cases clean_copy_passes minimal_layered_tree_passes
    firmware_including_a_host_sim_header hal_including_the_app firmware_game_including_core
    host_sim_including_tools_headers lower_host_sim_folder_including_a_higher_one
    lower_library_linking_a_higher_one lower_library_linking_a_higher_one_in_one_cmake_file link_cycle
    cmakelists_first_line_differs_from_layers_toml architecture_doc_lacking_a_folder_line unknown_folders_are_errors broken_rules_file
    intended_host_sim_layout)
set(sizes_cases a_501_line_source_fails_and_500_passes an_81_line_function_fails_and_80_passes
    tests_are_exempt_from_the_file_rule_not_the_function_rule listed_generated_tables_are_exempt_with_a_reason
    minimal_tree_passes)
foreach(check Layering Sizes)
  string(TOLOWER ${check} name)
  foreach(case IN LISTS ${name}_cases)
    add_test(NAME check.${name}.${case}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.py ${check}.test_${case})
    set_tests_properties(check.${name}.${case} PROPERTIES LABELS check TIMEOUT 120)
  endforeach()
endforeach()
# ./alley tidy's runner (tools/tidy/tidy.py) on a planted file with known clang-tidy findings.
foreach(case new_findings_fail_and_the_baseline_accepts_them a_second_identical_finding_is_new_and_a_fixed_one_is_reported
             usage_errors_exit_2)
  add_test(NAME check.tidy.${case} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tidy_test.py Tidy.test_${case})
  set_tests_properties(check.tidy.${case} PROPERTIES LABELS check TIMEOUT 300)
endforeach()
# The docs: tools/check/docs_check.py (./alley check) and the doc-examples runner on planted trees.
foreach(case DocsCheck.test_clean_docs_pass DocsCheck.test_this_repository_passes
             DocsCheck.test_each_kind_of_finding_names_file_and_line DocsCheck.test_history_patterns_spare_present_tense
             DocExamples.test_examples_run_in_a_scratch_copy_with_the_build_linked
             DocExamples.test_a_failing_command_names_file_line_command_exit_and_stderr
             DocExamples.test_skipped_blocks_are_listed_with_their_reason_and_timeouts_fail DocExamples.test_usage_errors_exit_2
             DocExamples.test_an_example_that_rewrites_a_doc_must_write_what_the_checkout_has)
  string(REGEX REPLACE "^([A-Za-z]+)\\.test_" "check.docs.\\1." name ${case})
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py ${case})
  set_tests_properties(${name} PROPERTIES LABELS check TIMEOUT 120)
endforeach()
# Every shell example of README.md and docs/**/*.md, run in a scratch copy against this build tree
# (tools/check/doc_examples.py); blocks marked `doc-test: skip` are listed with their reason.
add_test(NAME docs.examples COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/check/doc_examples.py
         --build ${CMAKE_BINARY_DIR})
set_tests_properties(docs.examples PROPERTIES LABELS "check;docs" TIMEOUT 1800)
