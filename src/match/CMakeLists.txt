find_package(ZLIB REQUIRED)
kicklab_library(match DEPS kicklab_server ZLIB::ZLIB nlohmann_json::nlohmann_json)
