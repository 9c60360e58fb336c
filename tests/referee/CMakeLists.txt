kicklab_test(referee DEPS kicklab_referee kicklab_server)
