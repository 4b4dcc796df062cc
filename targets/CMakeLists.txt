# Cross-build checks of the firmware for a Cortex-M4F (targets/cortex-m4): every header
# compiles on its own with arm-none-eabi-g++, the image links without heap or exceptions
# (and prints its flash and RAM use), and the image run under qemu prints the same
# per-tick outputs as the host build of the same replay. A missing cross-compiler or qemu
# FAILS these tests (naming the tool and its Debian package), it never skips them: a
# firmware nobody compiled for its target is not checked. Leaving them out is explicit:
# -DSERVOPNEU_FIRMWARE_TARGET=OFF.
option(SERVOPNEU_FIRMWARE_TARGET "Run the Cortex-M4 cross-build checks (label firmware_target)" ON)

add_executable(firmware_replay_host ${CMAKE_CURRENT_LIST_DIR}/cortex-m4/host_replay.cpp)
target_include_directories(firmware_replay_host PRIVATE ${SERVOPNEU_ROOT_targets})
target_link_libraries(firmware_replay_host PRIVATE servopneu::firmware servopneu_warnings)
# Same rounding as the image: no fused multiply-add on either side.
target_compile_options(firmware_replay_host PRIVATE -ffp-contract=off)

# The twin's end of the unit image's lockstep sensor link, and the host build of the same
# unit beside it (targets/cortex-m4/run-qemu-unit.sh). A test program: it needs the twin.
if(TARGET servopneu::sim)
  add_executable(firmware_twin_bridge ${PROJECT_SOURCE_DIR}/tests/firmware/rtu_twin_bridge.cpp)
  target_include_directories(firmware_twin_bridge PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(firmware_twin_bridge PRIVATE servopneu::sim servopneu_warnings)
  target_compile_options(firmware_twin_bridge PRIVATE -ffp-contract=off)
endif()

if(SERVOPNEU_BUILD_TESTS AND SERVOPNEU_FIRMWARE_TARGET)
  # Said at configure time too, so that nobody first learns it from a failed test.
  foreach(tool arm-none-eabi-g++ qemu-system-arm)
    string(MAKE_C_IDENTIFIER "SERVOPNEU_TOOL_${tool}" var)
    find_program(${var} ${tool})
    if(NOT ${var})
      if(tool STREQUAL "qemu-system-arm")
        set(package "qemu-system-arm")
      else()
        set(package "gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib")
      endif()
      message(WARNING "${tool} not found: the firmware_target tests will FAIL. Install "
                      "${package} (bash scripts/install-deps.sh), or configure with "
                      "-DSERVOPNEU_FIRMWARE_TARGET=OFF to leave the cross-build checks out.")
    endif()
  endforeach()
  set(cm4 ${CMAKE_CURRENT_LIST_DIR}/cortex-m4)
  set(out ${CMAKE_BINARY_DIR}/targets)
  add_test(NAME firmware_headers_cortex_m4
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-firmware.sh)
  add_test(NAME firmware_image_cortex_m4
           COMMAND bash ${cm4}/build-image.sh ${out}/cortex-m4-image)
  add_test(NAME firmware_qemu_replay_cortex_m4
           COMMAND bash ${cm4}/run-qemu-replay.sh ${out}/cortex-m4-qemu
                   $<TARGET_FILE:firmware_replay_host>)
  # The unit image: PositioningUnit<float> with its RTU slave, under qemu with the twin in
  # the loop (run-qemu-unit.sh; pymodbus and mbpoll from Debian).
  if(TARGET firmware_twin_bridge)
    foreach(check parameters move figures)
      add_test(NAME firmware_qemu_unit_${check}_cortex_m4
               COMMAND bash ${cm4}/run-qemu-unit.sh ${check} ${out}/cortex-m4-unit-${check}
                       $<TARGET_FILE:firmware_twin_bridge>)
      # RESOURCE_LOCK: the pty link under qemu times its silences; beside the real-time
      # tests on two cores the PLC script saw split frames.
      set_tests_properties(firmware_qemu_unit_${check}_cortex_m4
                           PROPERTIES TIMEOUT 900 LABELS firmware_target RESOURCE_LOCK realtime)
    endforeach()
  endif()
  # The scripts above fail, not skip, when a tool is missing; this proves it.
  add_test(NAME firmware_target_missing_tool_fails COMMAND bash ${cm4}/missing-tool-test.sh)
  set_tests_properties(firmware_headers_cortex_m4 firmware_image_cortex_m4
                       firmware_qemu_replay_cortex_m4 firmware_target_missing_tool_fails
                       PROPERTIES TIMEOUT 600 LABELS firmware_target)
endif()
