# The Python module servopneu (docs/python.md): pybind11 from Debian's pybind11-dev, for
# Debian's /usr/bin/python3. Built into build/python/servopneu/ beside the package's
# Python files, so PYTHONPATH=build/python imports it. Skipped without pybind11.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, not a pyenv or venv on the PATH
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND OR NOT TARGET servopneu::sim)
  message(STATUS "python/: pybind11-dev or python3-dev missing, the module is not built")
  return()
endif()

# A shared module links the static libraries: they must be position independent.
set_target_properties(servopneu_sim servopneu_plant PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(SERVOPNEU_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR})
set(package_dir ${SERVOPNEU_PYTHON_DIR}/servopneu)
file(GLOB module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimization of the whole sim library on every link (slow on
# two cores for no measured gain; the runs are in the sim library's own code).
pybind11_add_module(servopneu_python MODULE NO_EXTRAS ${module_sources})
set_target_properties(servopneu_python PROPERTIES OUTPUT_NAME _servopneu LIBRARY_OUTPUT_DIRECTORY
                                                  ${package_dir})
target_include_directories(servopneu_python PRIVATE ${SERVOPNEU_ROOT_python})
target_link_libraries(servopneu_python PRIVATE servopneu::sim servopneu_warnings)

# The package's Python files next to the module (copied on every build that changed them).
file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/servopneu/*.py)
set(copied)
foreach(file ${package_files})
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${file}
                     ${package_dir}/${name} DEPENDS ${file})
  list(APPEND copied ${package_dir}/${name})
endforeach()
add_custom_target(servopneu_python_package ALL DEPENDS ${copied})
add_dependencies(servopneu_python servopneu_python_package)

# `servopneu sweep --dask` hands over to this interpreter and package.
if(TARGET servopneu)
  target_compile_definitions(servopneu PRIVATE SERVOPNEU_PYTHON_DIR="${SERVOPNEU_PYTHON_DIR}"
                                               SERVOPNEU_PYTHON="${Python3_EXECUTABLE}")
endif()

if(SERVOPNEU_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  enable_testing()  # python/ comes before the top level's enable_testing()
  add_subdirectory(tests)
endif()
