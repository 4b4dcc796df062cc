# The soak and fault-injection run of `servopneu serve` (tests/soak/soak_test.py). The
# script's own default is 600 s; under ctest it runs SERVOPNEU_SOAK_SECONDS (120 s by
# default, so it fits beside the other tests): configure with -DSERVOPNEU_SOAK_SECONDS=600
# for the full run.
set(SERVOPNEU_SOAK_SECONDS 120 CACHE STRING "duration of the soak ctest, in seconds")
if(TARGET servopneu)
  add_test(NAME soak.serve
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/soak_test.py
                   $<TARGET_FILE:servopneu> --seconds ${SERVOPNEU_SOAK_SECONDS})
  # Bounded: the phases take the duration, start-ups and the last fault up to a minute more.
  math(EXPR soak_timeout "${SERVOPNEU_SOAK_SECONDS} + 120")
  # RESOURCE_LOCK: the tick's deadlines are measured; nothing else real-time runs meanwhile.
  set_tests_properties(soak.serve PROPERTIES LABELS soak TIMEOUT ${soak_timeout}
                                             RESOURCE_LOCK realtime)
endif()
