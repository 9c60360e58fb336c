find_package(ZLIB REQUIRED)
kicklab_test(web DEPS kicklab_web kicklab_server ZLIB::ZLIB)
# The end-to-end test runs the kicklab binary (`kicklab view`).
add_dependencies(test_web kicklab)
