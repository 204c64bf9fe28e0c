# cmake -DOUT=file.cpp -DJS=report.js -DCSS=report.css -P embed_assets.cmake
# Writes the assets as raw string literals (run at build time, so an edit of
# an asset rebuilds the program).
file(READ ${JS} js)
file(READ ${CSS} css)
foreach(text js css)
  string(FIND "${${text}}" ")cavopt_asset\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${text} contains the raw string delimiter")
  endif()
endforeach()
file(WRITE ${OUT}.tmp "// Generated from report/assets by embed_assets.cmake; do not edit.\n"
     "#include \"report/report_assets.hpp\"\n"
     "namespace cavopt {\n"
     "const char* const kReportJs = R\"cavopt_asset(${js})cavopt_asset\";\n"
     "const char* const kReportCss = R\"cavopt_asset(${css})cavopt_asset\";\n"
     "}  // namespace cavopt\n")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
