# One test executable per layer; each folder globs its own *_test.cpp files so that
# adding a test never touches a shared file.
function(servopneu_add_test_dir dir target)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  if(sources AND TARGET ${ARGV2})
    add_executable(${target} ${sources})
    # Tests see the whole tree (their own helpers under tests/ included).
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest_main servopneu_warnings)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${dir})
  endif()
endfunction()

servopneu_add_test_dir(firmware firmware_tests servopneu::firmware)
servopneu_add_test_dir(plant plant_tests servopneu::plant)
servopneu_add_test_dir(sim sim_tests servopneu::sim)
if(TARGET sim_tests)
  # Tests that read the shipped scenario files.
  target_compile_definitions(sim_tests PRIVATE SERVOPNEU_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(TARGET servopneu::modbus)
  servopneu_add_test_dir(io io_tests servopneu::modbus servopneu::sim)
  if(TARGET io_tests AND TARGET servopneu::web)
    # The operating window's server, driven by an HTTP client (cpp-httplib).
    find_package(nlohmann_json REQUIRED)
    target_link_libraries(io_tests PRIVATE servopneu::web PkgConfig::CPP_HTTPLIB
                                           nlohmann_json::nlohmann_json)
  endif()
endif()
# The layers' include roots keep out what a layer may not include (label layering).
add_subdirectory(layering)
# End-to-end tests (CLI, Modbus clients, browser) register themselves here.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/CMakeLists.txt)
  add_subdirectory(e2e)
endif()
# The documents stand on their own (label docs).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/docs/CMakeLists.txt)
  add_subdirectory(docs)
endif()
# The soak and fault-injection run (label soak, SERVOPNEU_SOAK_SECONDS).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/soak/CMakeLists.txt)
  add_subdirectory(soak)
endif()
