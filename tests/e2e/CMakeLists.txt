# End-to-end tests: the programs run as a user runs them. Each script is one ctest test.
set(SERVOPNEU_PYTHON /usr/bin/python3)
if(TARGET servopneu)
  add_test(NAME e2e.cli_run
           COMMAND ${SERVOPNEU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli_run_test.py
                   $<TARGET_FILE:servopneu> ${PROJECT_SOURCE_DIR})
  set_tests_properties(e2e.cli_run PROPERTIES LABELS e2e TIMEOUT 300)
endif()
if(TARGET servopneu)
  add_test(NAME e2e.sweep
           COMMAND ${SERVOPNEU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.py
                   $<TARGET_FILE:servopneu> ${PROJECT_SOURCE_DIR})
  set_tests_properties(e2e.sweep PROPERTIES LABELS e2e TIMEOUT 300)
  add_test(NAME e2e.report
           COMMAND ${SERVOPNEU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/report_test.py
                   $<TARGET_FILE:servopneu> ${PROJECT_SOURCE_DIR})
  set_tests_properties(e2e.report PROPERTIES LABELS e2e TIMEOUT 300)
endif()
