# The Python module (python/): its own checks, and a TraCI-driven platoon against the C++ bridge.
# Both run the Debian python3 with the built module first on PYTHONPATH and SUMO's TraCI client.
if(NOT TARGET l2d_python)
  return()
endif()
set(L2D_PY_ENV "PYTHONPATH=$<TARGET_FILE_DIR:l2d_python>" "SUMO_HOME=/usr/share/sumo")
add_test(NAME python.bindings COMMAND ${L2D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bindings_test.py)
# The installed type stubs (python/learn2drive.pyi) against the built module: names, parameters, defaults.
add_test(NAME python.stubs COMMAND ${L2D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/stubs_test.py
         ${PROJECT_SOURCE_DIR}/python/learn2drive.pyi)
add_test(NAME python.traci_platoon_matches_bridge
         COMMAND ${L2D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/traci_platoon_test.py
                 --cli $<TARGET_FILE:learn2drive> --work ${CMAKE_CURRENT_BINARY_DIR}/traci-platoon)
set_tests_properties(python.bindings python.stubs python.traci_platoon_matches_bridge PROPERTIES
                     ENVIRONMENT "${L2D_PY_ENV}" LABELS "python")
set_tests_properties(python.traci_platoon_matches_bridge PROPERTIES TIMEOUT 600 LABELS "python;sumo")
