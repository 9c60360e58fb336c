kicklab_test(protocol DEPS kicklab_protocol nlohmann_json::nlohmann_json)
