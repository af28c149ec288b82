# Bundles the page (cmake -P, from web/CMakeLists.txt): esbuild from web/node_modules turns
# src/main.js (and the CSS it imports) into OUT/assets/app.js and app.css, and src/index.html
# is copied to OUT/index.html, last, so that a failed bundle leaves no page behind.
#   cmake -DWEB_DIR=web -DOUT=build/web -P web/build.cmake
set(esbuild ${WEB_DIR}/node_modules/.bin/esbuild)
if(NOT EXISTS ${esbuild})
  message("sbcorla_web: the page is not built: web/node_modules is missing (run `npm ci` in web/, "
          "or scripts/setup.sh); `sbcorla serve` answers / with a note")
  return()
endif()
file(MAKE_DIRECTORY ${OUT}/assets)
execute_process(
  COMMAND ${esbuild} ${WEB_DIR}/src/main.js --bundle --minify --target=es2022 --format=iife
          --legal-comments=none --log-level=warning --outfile=${OUT}/assets/app.js
  RESULT_VARIABLE failed)
if(failed)
  file(REMOVE ${OUT}/index.html)
  message(FATAL_ERROR "sbcorla_web: esbuild failed")
endif()
file(COPY_FILE ${WEB_DIR}/src/index.html ${OUT}/index.html)
