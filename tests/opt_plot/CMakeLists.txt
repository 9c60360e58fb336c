kicklab_test(opt_plot DEPS kicklab_opt_plot PkgConfig::CAIRO)
