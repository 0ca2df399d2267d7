# cmake --install into a temporary prefix, then a user's project built against it (tests/consumer)
# and the installed binary and Python module run from outside the source tree (consumer_test.sh).
if(TARGET l2d_python)
  set(L2D_TEST_PYSITE ${L2D_PYTHON_INSTALL_DIR})
else()
  set(L2D_TEST_PYSITE -)
endif()
add_test(NAME consumer.install_build_run
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${L2D_TEST_PYSITE})
set_tests_properties(consumer.install_build_run PROPERTIES TIMEOUT 600 LABELS "install;cli")
