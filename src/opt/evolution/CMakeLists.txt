# Jouandeau & Hugel's anytime evolution (Alg. 1) with the pickOut acceptance test (Alg. 2), built on CLOP.
kicklab_library(opt_evolution DEPS kicklab_opt kicklab_opt_clop)
