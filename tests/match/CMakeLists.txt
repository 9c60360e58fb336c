kicklab_test(match DEPS kicklab_match)
# The end-to-end tests run the kicklab binary (`kicklab match`, `kicklab replay`).
add_dependencies(test_match kicklab)
