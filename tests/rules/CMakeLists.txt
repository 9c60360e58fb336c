kicklab_test(rules DEPS kicklab_server)
