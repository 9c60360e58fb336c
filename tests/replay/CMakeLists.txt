kicklab_test(replay DEPS kicklab_server nlohmann_json::nlohmann_json)
