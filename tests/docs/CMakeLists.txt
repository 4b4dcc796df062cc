# The documents stand on their own (tests/docs/self_contained_test.py): no reference to
# design notes or folders outside the repository, and every docs/NAME.md "Heading" pointer
# names a heading that exists. Needs no build target.
add_test(NAME docs.self_contained
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/self_contained_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.self_contained PROPERTIES LABELS docs TIMEOUT 60)
