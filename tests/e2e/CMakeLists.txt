# End-to-end tests: the programs run as a user runs them. Each script is one ctest test.
set(SERVOPNEU_PYTHON /usr/bin/python3)
find_program(SERVOPNEU_NODE node)

# servopneu_e2e(NAME SCRIPT [TIMEOUT s] [REALTIME] [WITH_SOURCE] [WEB])
# runs tests/e2e/SCRIPT with the servopneu binary as its first argument, then the source
# tree (WITH_SOURCE) or, for a page test in headless Chromium (WEB: node, needs web/dist from
# scripts/build-web.sh), the build directory. REALTIME tests run the real-time twin
# against wall-clock deadlines and never overlap each other (RESOURCE_LOCK realtime).
function(servopneu_e2e name script)
  cmake_parse_arguments(E2E "REALTIME;WITH_SOURCE;WEB" "TIMEOUT" "" ${ARGN})
  if(NOT TARGET servopneu)
    return()
  endif()
  if(E2E_WEB)
    if(NOT TARGET servopneu::web OR NOT SERVOPNEU_NODE)
      return()
    endif()
    set(runner ${SERVOPNEU_NODE})
    set(extra ${CMAKE_CURRENT_BINARY_DIR})
  else()
    set(runner ${SERVOPNEU_PYTHON})
    set(extra "")
    if(E2E_WITH_SOURCE)
      set(extra ${PROJECT_SOURCE_DIR})
    endif()
  endif()
  if(NOT E2E_TIMEOUT)
    set(E2E_TIMEOUT 300)
  endif()
  add_test(NAME ${name} COMMAND ${runner} ${CMAKE_CURRENT_SOURCE_DIR}/${script}
                                $<TARGET_FILE:servopneu> ${extra})
  set_tests_properties(${name} PROPERTIES LABELS e2e TIMEOUT ${E2E_TIMEOUT})
  if(E2E_REALTIME)
    set_tests_properties(${name} PROPERTIES RESOURCE_LOCK realtime)
  endif()
endfunction()

servopneu_e2e(e2e.cli_run cli_run_test.py WITH_SOURCE)
servopneu_e2e(e2e.sweep sweep_test.py WITH_SOURCE)
# scripts/product_targets.py: the default law against its targets, on the quick grid.
servopneu_e2e(e2e.product_targets product_targets_test.py WITH_SOURCE)
servopneu_e2e(e2e.report report_test.py WITH_SOURCE)
servopneu_e2e(e2e.tune tune_test.py WITH_SOURCE)
servopneu_e2e(e2e.cli_usage cli_usage_test.py WITH_SOURCE TIMEOUT 120)
servopneu_e2e(e2e.modbus modbus_test.py REALTIME)
# docs/plc.md's walk-through (docs/examples/plc_move.sh, mbpoll) against serve.
servopneu_e2e(e2e.plc_walkthrough plc_walkthrough_test.py WITH_SOURCE REALTIME)
# 100 PLC moves in a row with the default window.
servopneu_e2e(e2e.plc_hundred_moves plc_hundred_moves_test.py REALTIME TIMEOUT 600)
# docs/commissioning.md's walk-through: mode -1 over pymodbus, save, restart, read back.
servopneu_e2e(e2e.commissioning_modbus commissioning_modbus_test.py WITH_SOURCE REALTIME)
# docs/plc.md's homing and records: fixed-stop homing, absolute moves, a chain of three
# records, persistence over a restart, and the walk-through script as written.
servopneu_e2e(e2e.plc_homing_records plc_homing_records_test.py WITH_SOURCE REALTIME)
# docs/plc.md's force mode: pressing against a spring on the twin, the missing
# workpiece's stroke fault, the refusal without pressure sensors, and the walk-through.
servopneu_e2e(e2e.plc_force plc_force_test.py WITH_SOURCE REALTIME)
# docs/onoff.md: the on/off valve actuator over pymodbus (enable, two moves, target
# reached, the valves pulsing, the safe state closing them) and the refused mismatch.
servopneu_e2e(e2e.plc_onoff plc_onoff_test.py WITH_SOURCE REALTIME)
# The operating window (docs/operating-window.md): the page, the commissioning page with
# backup, restore and the PLC objects, homing and position records, a press in force mode.
servopneu_e2e(e2e.web web_test.mjs WEB REALTIME)
servopneu_e2e(e2e.web_commissioning web_commissioning_test.mjs WEB REALTIME)
servopneu_e2e(e2e.web_records web_records_test.mjs WEB REALTIME)
servopneu_e2e(e2e.web_force web_force_test.mjs WEB REALTIME)

if(EXISTS ${PROJECT_SOURCE_DIR}/tests/fuzz/run.sh)
  add_test(NAME fuzz.register_map COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run.sh 30 ${CMAKE_BINARY_DIR}/fuzz)
  # The fuzzer saturates a core for its 30 s: it never overlaps the tests that run the
  # real-time twin against wall-clock deadlines.
  # The time limits cover the ASan build before the 30 s: the operating window's sources
  # took over 300 s to build on 2 cores busy with other builds.
  set_tests_properties(fuzz.register_map PROPERTIES LABELS fuzz TIMEOUT 600 RESOURCE_LOCK realtime)
  # The scenario loader (TOML reader, keys, the unit's parameter checks): 30 s of fuzzing
  # after an ASan build of the loader's sources (kept while they do not change).
  add_test(NAME fuzz.scenario
           COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run.sh 30 ${CMAKE_BINARY_DIR}/fuzz scenario)
  set_tests_properties(fuzz.scenario PROPERTIES LABELS fuzz TIMEOUT 600 RESOURCE_LOCK realtime)
  add_test(NAME fuzz.http_api
           COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run.sh 30 ${CMAKE_BINARY_DIR}/fuzz http_api)
  set_tests_properties(fuzz.http_api PROPERTIES LABELS fuzz TIMEOUT 900 RESOURCE_LOCK realtime)
endif()
