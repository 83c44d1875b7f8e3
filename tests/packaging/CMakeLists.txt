# The packaged documentation: `cmake --install --component doc` into a temporary prefix, then
# check-doc-install.sh looks at what the .deb would hold (copyright, changelog.gz, man pages).
add_test(NAME packaging_doc_install
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check-doc-install.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
                 ${PROJECT_VERSION} $<$<TARGET_EXISTS:mtp>:$<TARGET_FILE:mtp>>)
