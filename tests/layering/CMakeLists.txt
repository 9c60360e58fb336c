kicklab_test(layering DEPS)
