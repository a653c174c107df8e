# tests/install/: the installation (cmake --install, what `make install` runs)
# into a temporary root, moved elsewhere, run with the source and build trees
# hidden (a private mount namespace: root, else skipped with 77).
tiltwin_next_domain(install_dom)
add_test(NAME install_moved COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_moved.sh ${PROJECT_SOURCE_DIR}
         ${PROJECT_BINARY_DIR} ${install_dom})
set_tests_properties(install_moved PROPERTIES TIMEOUT 90 SKIP_RETURN_CODE 77 LABELS "install;dds")
