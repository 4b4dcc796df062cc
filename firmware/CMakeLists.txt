# The firmware is header-only C++20 with no dependency beyond the freestanding headers,
# so the same sources compile for the host (tests, twin) and for a microcontroller
# (targets/cortex-m4).
add_library(servopneu_firmware INTERFACE)
target_include_directories(servopneu_firmware INTERFACE ${SERVOPNEU_ROOT_firmware})
add_library(servopneu::firmware ALIAS servopneu_firmware)
# Every header on its own, with nothing but firmware/ to include (cmake/layers.cmake).
servopneu_header_check(firmware ${PROJECT_SOURCE_DIR}/firmware/*.hpp)
