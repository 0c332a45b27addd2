# The installed layout (issue 9): `cmake --install` into a temporary prefix, then the
# installed binary serves the front end, the built-in maps and a picture from another
# folder, without the source tree; and fails naming the places looked in when its data or
# its renderer is missing.
add_test(NAME install.layout_and_serve
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
    ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR} ${HEXPLAN_SOURCE_ROOT} ${PROJECT_VERSION}
    ${CMAKE_INSTALL_BINDIR} ${HEXPLAN_INSTALL_PKGLIBDIR} ${HEXPLAN_INSTALL_DATADIR})
set_tests_properties(install.layout_and_serve PROPERTIES TIMEOUT 120)
