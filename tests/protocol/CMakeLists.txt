kicklab_test(protocol DEPS kicklab_protocol)
