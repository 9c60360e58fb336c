kicklab_test(opt_core DEPS kicklab_opt)
