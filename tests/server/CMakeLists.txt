kicklab_test(server DEPS kicklab_server)
