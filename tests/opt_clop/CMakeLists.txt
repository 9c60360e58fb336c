kicklab_test(opt_clop DEPS kicklab_opt_clop)
