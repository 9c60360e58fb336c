find_package(ZLIB REQUIRED)
kicklab_library(match DEPS kicklab_server kicklab_agent ZLIB::ZLIB nlohmann_json::nlohmann_json)
