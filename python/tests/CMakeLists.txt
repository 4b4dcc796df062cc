# The Python package's tests and examples under ctest (label python), run by Debian's
# /usr/bin/python3 against the module just built (PYTHONPATH=build/python).
set(python_env "PYTHONPATH=${SERVOPNEU_PYTHON_DIR}" "MPLBACKEND=Agg"
               "SERVOPNEU_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
if(TARGET servopneu)
  list(APPEND python_env "SERVOPNEU_CLI=$<TARGET_FILE:servopneu>")
endif()
function(servopneu_python_test name timeout)
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${ARGN}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES LABELS python TIMEOUT ${timeout}
                                          ENVIRONMENT "${python_env}")
endfunction()

set(pytest -m pytest -q -p no:cacheprovider)
servopneu_python_test(python.api 180 ${pytest} ${CMAKE_CURRENT_SOURCE_DIR}/test_api.py)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_dask.py)
  servopneu_python_test(python.dask 300 ${pytest} ${CMAKE_CURRENT_SOURCE_DIR}/test_dask.py)
  servopneu_python_test(python.dask_tune 400 ${pytest}
                        ${CMAKE_CURRENT_SOURCE_DIR}/test_dask_tune.py)
endif()
# The examples as a user runs them, each writing its figure into the test's folder.
file(GLOB examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/examples/*.py)
foreach(example ${examples})
  get_filename_component(name ${example} NAME_WE)
  servopneu_python_test(python.example.${name} 180 ${example} --out
                        ${CMAKE_CURRENT_BINARY_DIR}/${name}.png)
endforeach()
