# Cross-build checks of the firmware for a Cortex-M4F (targets/cortex-m4): every header
# compiles on its own with arm-none-eabi-g++, the image links without heap or exceptions
# (and prints its flash and RAM use), and the image run under qemu prints the same
# per-tick outputs as the host build of the same replay. Each test reports "skipped"
# (exit 77) where arm-none-eabi-g++ or qemu-system-arm is missing.
add_executable(firmware_replay_host ${CMAKE_CURRENT_LIST_DIR}/cortex-m4/host_replay.cpp)
target_link_libraries(firmware_replay_host PRIVATE servopneu::firmware servopneu_warnings)
# Same rounding as the image: no fused multiply-add on either side.
target_compile_options(firmware_replay_host PRIVATE -ffp-contract=off)

if(SERVOPNEU_BUILD_TESTS)
  set(cm4 ${CMAKE_CURRENT_LIST_DIR}/cortex-m4)
  set(out ${CMAKE_BINARY_DIR}/targets)
  add_test(NAME firmware_headers_cortex_m4
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-firmware.sh)
  add_test(NAME firmware_image_cortex_m4
           COMMAND bash ${cm4}/build-image.sh ${out}/cortex-m4-image)
  add_test(NAME firmware_qemu_replay_cortex_m4
           COMMAND bash ${cm4}/run-qemu-replay.sh ${out}/cortex-m4-qemu
                   $<TARGET_FILE:firmware_replay_host>)
  set_tests_properties(firmware_headers_cortex_m4 firmware_image_cortex_m4
                       firmware_qemu_replay_cortex_m4
                       PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS firmware_target)
endif()
