# The browser viewer's server (HTTP, WebSocket). Boost.Beast is header-only; it runs on boost::asio, kept in
# this folder's own files and thread, apart from the standalone asio of the simulator's server.
find_package(Boost 1.74 REQUIRED)
kicklab_library(web DEPS kicklab_match Boost::headers Threads::Threads nlohmann_json::nlohmann_json)

include(${PROJECT_SOURCE_DIR}/cmake/viewer.cmake)
