# Evaluators: in process, local worker processes (fork + pipes) and MPI ranks.
kicklab_library(opt_eval DEPS kicklab_opt MPI::MPI_CXX Threads::Threads)
