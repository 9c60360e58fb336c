kicklab_test(sim DEPS kicklab_sim)
