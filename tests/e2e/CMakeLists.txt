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
  add_test(NAME e2e.tune
           COMMAND ${SERVOPNEU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tune_test.py
                   $<TARGET_FILE:servopneu> ${PROJECT_SOURCE_DIR})
  set_tests_properties(e2e.tune PROPERTIES LABELS e2e TIMEOUT 300)
endif()
if(TARGET servopneu)
  add_test(NAME e2e.modbus
           COMMAND ${SERVOPNEU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/modbus_test.py $<TARGET_FILE:servopneu>)
  # RESOURCE_LOCK: the real-time twin wants a quiet machine while its deadlines are checked.
  set_tests_properties(e2e.modbus PROPERTIES LABELS e2e TIMEOUT 300 RESOURCE_LOCK realtime)
endif()
if(TARGET servopneu)
  add_test(NAME e2e.cli_usage
           COMMAND ${SERVOPNEU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli_usage_test.py
                   $<TARGET_FILE:servopneu> ${PROJECT_SOURCE_DIR})
  set_tests_properties(e2e.cli_usage PROPERTIES LABELS e2e TIMEOUT 120)
  # docs/plc.md's walk-through (docs/examples/plc_move.sh, mbpoll) against serve.
  add_test(NAME e2e.plc_walkthrough
           COMMAND ${SERVOPNEU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plc_walkthrough_test.py
                   $<TARGET_FILE:servopneu> ${PROJECT_SOURCE_DIR})
  set_tests_properties(e2e.plc_walkthrough PROPERTIES LABELS e2e TIMEOUT 300
                                                      RESOURCE_LOCK realtime)
  # 100 PLC moves in a row with the default window (tests/e2e/plc_hundred_moves_test.py).
  add_test(NAME e2e.plc_hundred_moves
           COMMAND ${SERVOPNEU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plc_hundred_moves_test.py
                   $<TARGET_FILE:servopneu>)
  set_tests_properties(e2e.plc_hundred_moves PROPERTIES LABELS e2e TIMEOUT 600
                                                        RESOURCE_LOCK realtime)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/tests/fuzz/run.sh)
  add_test(NAME fuzz.register_map COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run.sh 30 ${CMAKE_BINARY_DIR}/fuzz)
  # The fuzzer saturates a core for its 30 s: it never overlaps the tests that run the
# real-time twin against wall-clock deadlines.
  set_tests_properties(fuzz.register_map PROPERTIES LABELS fuzz TIMEOUT 300 RESOURCE_LOCK realtime)
  # The scenario loader (TOML reader, keys, the unit's parameter checks): 30 s of fuzzing
  # after an ASan build of the loader's sources (kept while they do not change).
  add_test(NAME fuzz.scenario
           COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run.sh 30 ${CMAKE_BINARY_DIR}/fuzz scenario)
  set_tests_properties(fuzz.scenario PROPERTIES LABELS fuzz TIMEOUT 600 RESOURCE_LOCK realtime)
  add_test(NAME fuzz.http_api
           COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run.sh 30 ${CMAKE_BINARY_DIR}/fuzz http_api)
  set_tests_properties(fuzz.http_api PROPERTIES LABELS fuzz TIMEOUT 300 RESOURCE_LOCK realtime)
endif()
# The operating window in headless Chromium (needs web/dist: scripts/build-web.sh).
find_program(SERVOPNEU_NODE node)
if(TARGET servopneu AND TARGET servopneu::web AND SERVOPNEU_NODE)
  add_test(NAME e2e.web
           COMMAND ${SERVOPNEU_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/web_test.mjs
                   $<TARGET_FILE:servopneu> ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(e2e.web PROPERTIES LABELS e2e TIMEOUT 300 RESOURCE_LOCK realtime)
endif()
# The commissioning page, backup and restore, the PLC objects (docs/operating-window.md).
if(TARGET servopneu AND TARGET servopneu::web AND SERVOPNEU_NODE)
  add_test(NAME e2e.web_commissioning
           COMMAND ${SERVOPNEU_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/web_commissioning_test.mjs
                   $<TARGET_FILE:servopneu> ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(e2e.web_commissioning PROPERTIES LABELS e2e TIMEOUT 300
                                                       RESOURCE_LOCK realtime)
endif()
# Homing and position records from the page (docs/operating-window.md).
if(TARGET servopneu AND TARGET servopneu::web AND SERVOPNEU_NODE)
  add_test(NAME e2e.web_records
           COMMAND ${SERVOPNEU_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/web_records_test.mjs
                   $<TARGET_FILE:servopneu> ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(e2e.web_records PROPERTIES LABELS e2e TIMEOUT 300 RESOURCE_LOCK realtime)
endif()
if(TARGET servopneu)
  # docs/commissioning.md's walk-through: mode -1 over pymodbus, save, restart, read back.
  add_test(NAME e2e.commissioning_modbus
           COMMAND ${SERVOPNEU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/commissioning_modbus_test.py
                   $<TARGET_FILE:servopneu> ${PROJECT_SOURCE_DIR})
  set_tests_properties(e2e.commissioning_modbus PROPERTIES LABELS e2e TIMEOUT 300
                                                          RESOURCE_LOCK realtime)
endif()
if(TARGET servopneu)
  # docs/plc.md's homing and records: fixed-stop homing, absolute moves, a chain of three
  # records, persistence over a restart, and the walk-through script as written.
  add_test(NAME e2e.plc_homing_records
           COMMAND ${SERVOPNEU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plc_homing_records_test.py
                   $<TARGET_FILE:servopneu> ${PROJECT_SOURCE_DIR})
  set_tests_properties(e2e.plc_homing_records PROPERTIES LABELS e2e TIMEOUT 300
                                                         RESOURCE_LOCK realtime)
endif()
if(TARGET servopneu)
  # docs/plc.md's force mode: pressing against a spring on the twin, the missing
  # workpiece's stroke fault, the refusal without pressure sensors, and the walk-through.
  add_test(NAME e2e.plc_force
           COMMAND ${SERVOPNEU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plc_force_test.py
                   $<TARGET_FILE:servopneu> ${PROJECT_SOURCE_DIR})
  set_tests_properties(e2e.plc_force PROPERTIES LABELS e2e TIMEOUT 300 RESOURCE_LOCK realtime)
endif()
if(TARGET servopneu)
  # docs/onoff.md: the on/off valve actuator over pymodbus (enable, two moves, target
  # reached, the valves pulsing, the safe state closing them) and the refused mismatch.
  add_test(NAME e2e.plc_onoff
           COMMAND ${SERVOPNEU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plc_onoff_test.py
                   $<TARGET_FILE:servopneu> ${PROJECT_SOURCE_DIR})
  set_tests_properties(e2e.plc_onoff PROPERTIES LABELS e2e TIMEOUT 300 RESOURCE_LOCK realtime)
endif()
