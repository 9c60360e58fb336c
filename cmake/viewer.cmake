# The `viewer` target: the browser viewer's page (viewer/, three.js + vite) built by `npm run build` into
# ${PROJECT_BINARY_DIR}/viewer, where `kicklab view` and `kicklab server --http` serve it from. It builds
# offline from viewer/node_modules, which scripts/install-deps.sh installs (npm ci) from package-lock.json.
# Without npm or node_modules the C++ build goes on without the page and the target says what to do.
set(KICKLAB_VIEWER_SOURCE "${PROJECT_SOURCE_DIR}/viewer")
set(KICKLAB_VIEWER_OUT "${PROJECT_BINARY_DIR}/viewer")
option(KICKLAB_BUILD_VIEWER "Build the viewer page with the kicklab target when npm and viewer/node_modules are there" ON)
find_program(KICKLAB_NPM npm)

if(KICKLAB_BUILD_VIEWER AND KICKLAB_NPM AND EXISTS "${KICKLAB_VIEWER_SOURCE}/node_modules" AND EXISTS "${KICKLAB_VIEWER_SOURCE}/package.json")
  # Rebuild when a source of the page changes (not when node_modules does: that is the install step's).
  file(GLOB viewer_top CONFIGURE_DEPENDS LIST_DIRECTORIES false "${KICKLAB_VIEWER_SOURCE}/*")
  file(GLOB_RECURSE viewer_tree CONFIGURE_DEPENDS "${KICKLAB_VIEWER_SOURCE}/src/*" "${KICKLAB_VIEWER_SOURCE}/public/*")
  add_custom_command(
    OUTPUT "${KICKLAB_VIEWER_OUT}/index.html"
    COMMAND ${CMAKE_COMMAND} -E env "KICKLAB_VIEWER_OUT=${KICKLAB_VIEWER_OUT}" ${KICKLAB_NPM} run build --silent
    COMMAND ${CMAKE_COMMAND} -E touch "${KICKLAB_VIEWER_OUT}/index.html"
    WORKING_DIRECTORY "${KICKLAB_VIEWER_SOURCE}"
    DEPENDS ${viewer_top} ${viewer_tree}
    COMMENT "viewer: npm run build -> ${KICKLAB_VIEWER_OUT}"
    VERBATIM)
  add_custom_target(viewer DEPENDS "${KICKLAB_VIEWER_OUT}/index.html")
  set_property(GLOBAL PROPERTY KICKLAB_VIEWER_WITH_KICKLAB ON)  # src/apps: kicklab depends on the page
else()
  set(why "viewer/node_modules is missing")
  if(NOT KICKLAB_BUILD_VIEWER)
    set(why "KICKLAB_BUILD_VIEWER is OFF")
  elseif(NOT KICKLAB_NPM)
    set(why "npm is not installed")
  endif()
  set(fix "run scripts/install-deps.sh, then cmake again")
  if(NOT KICKLAB_BUILD_VIEWER)
    set(fix "cmake -DKICKLAB_BUILD_VIEWER=ON")
  endif()
  message(STATUS "viewer: the browser viewer's page is not built (${why}): ${fix}")
  add_custom_target(viewer
    COMMAND ${CMAKE_COMMAND} -E echo "viewer: cannot build the page: ${why}; ${fix}"
    COMMAND ${CMAKE_COMMAND} -E false
    VERBATIM)
endif()
