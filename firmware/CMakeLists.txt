# The firmware is header-only C++20 with no dependency beyond the freestanding headers,
# so the same sources compile for the host (tests, twin) and for a microcontroller
# (targets/cortex-m4).
add_library(servopneu_firmware INTERFACE)
target_include_directories(servopneu_firmware INTERFACE ${PROJECT_SOURCE_DIR})
add_library(servopneu::firmware ALIAS servopneu_firmware)
