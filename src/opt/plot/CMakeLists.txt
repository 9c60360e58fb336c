# `kicklab plot RUN`: PNG plots of a run folder's history (cairo).
kicklab_library(opt_plot DEPS kicklab_opt nlohmann_json::nlohmann_json PkgConfig::CAIRO fmt::fmt)
