kicklab_test(opt_plot DEPS kicklab_opt_plot PkgConfig::CAIRO)
# cli_test.cpp runs `kicklab plot`.
if(TARGET test_opt_plot)
  add_dependencies(test_opt_plot kicklab)
endif()
