# The documents stand on their own (tests/docs/self_contained_test.py): nothing tracked
# points outside the repository, and every pointer to a docs page's heading resolves.
# Needs no build target.
add_test(NAME docs.self_contained
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/self_contained_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.self_contained PROPERTIES LABELS docs TIMEOUT 60)
