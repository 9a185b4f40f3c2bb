# The README's examples, run as written against the built imuwb and its simulator
# (tests/docs/readme_examples.sh says which blocks and how).
add_test(NAME docs.readme_examples
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_examples.sh ${CMAKE_SOURCE_DIR}/README.md
                 $<TARGET_FILE_DIR:imuwb>)
set_tests_properties(docs.readme_examples PROPERTIES LABELS docs TIMEOUT 120
                     ENVIRONMENT "IMUWB_DATA_DIR=${IMUWB_BUILD_DATA_DIR}")
