kicklab_library(sexp)
