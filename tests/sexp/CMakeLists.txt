kicklab_test(sexp DEPS kicklab_sexp)
