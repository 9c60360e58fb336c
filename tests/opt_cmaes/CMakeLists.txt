# pagmo (libpagmo-dev 2.18) is the reference CMA-ES: test-only, linked to this test alone.
find_package(pagmo REQUIRED)
kicklab_test(opt_cmaes DEPS kicklab_opt_cmaes Pagmo::pagmo)
