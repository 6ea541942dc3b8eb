# The API reference: `cmake --build build --target docs` writes build/docs/html from the
# headers' /// comments, when Doxygen is installed (optional: apt-get install doxygen).
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(DOXYGEN_PROJECT_NAME rayform)
  set(DOXYGEN_PROJECT_NUMBER ${PROJECT_VERSION})
  set(DOXYGEN_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/docs)
  set(DOXYGEN_GENERATE_LATEX NO)
  set(DOXYGEN_EXTRACT_ALL NO)
  set(DOXYGEN_EXCLUDE_SYMBOLS detail Eigen std)
  set(DOXYGEN_USE_MDFILE_AS_MAINPAGE ${PROJECT_SOURCE_DIR}/docs/guide.md)
  set(DOXYGEN_WARN_IF_UNDOCUMENTED NO)
  set(DOXYGEN_QUIET YES)
  doxygen_add_docs(docs ${PROJECT_SOURCE_DIR}/docs/guide.md ${PROJECT_SOURCE_DIR}/kernel/include
                   ${PROJECT_SOURCE_DIR}/reference/include ${PROJECT_BINARY_DIR}/include
                   COMMENT "API reference (Doxygen) in ${PROJECT_BINARY_DIR}/docs/html")
endif()
