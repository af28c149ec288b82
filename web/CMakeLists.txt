# The page `sbcorla serve` answers / with (web/README.md): bundled by esbuild from
# web/node_modules (`npm ci` in web/, which scripts/setup.sh runs) into the build tree's
# web/ (index.html, assets/app.js, assets/app.css), the server's default --web-root. Without
# web/node_modules the target only says so, and the page is not built.
file(GLOB_RECURSE sbcorla_web_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
set(SBCORLA_WEB_ROOT ${CMAKE_BINARY_DIR}/web)  # the server's default --web-root
if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/.bin/esbuild)
  message(STATUS "sbcorla: the web page needs `npm ci` in web/ (scripts/setup.sh runs it)")
endif()
add_custom_command(
  OUTPUT ${SBCORLA_WEB_ROOT}/index.html ${SBCORLA_WEB_ROOT}/assets/app.js ${SBCORLA_WEB_ROOT}/assets/app.css
  COMMAND ${CMAKE_COMMAND} -DWEB_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${SBCORLA_WEB_ROOT}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build.cmake
  DEPENDS ${sbcorla_web_sources} ${CMAKE_CURRENT_SOURCE_DIR}/build.cmake ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "Bundling the web page with esbuild"
  VERBATIM)
add_custom_target(sbcorla_web ALL DEPENDS ${SBCORLA_WEB_ROOT}/index.html ${SBCORLA_WEB_ROOT}/assets/app.js
                                           ${SBCORLA_WEB_ROOT}/assets/app.css)
