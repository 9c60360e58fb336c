kicklab_library(server DEPS kicklab_referee kicklab_sim kicklab_protocol spdlog::spdlog fmt::fmt Threads::Threads)
