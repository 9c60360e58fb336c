kicklab_test(opt_run DEPS kicklab_opt_run nlohmann_json::nlohmann_json)
