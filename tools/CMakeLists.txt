# Support libraries of the tools (data loaders, calibration), then the learn2drive binary.
set(L2D_TOOL_LIBS data train sweep ring CACHE STRING "Tool folders under tools/ to build")
foreach(lib ${L2D_TOOL_LIBS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/CMakeLists.txt)
    add_subdirectory(${lib})
  endif()
endforeach()

# Each subcommand lives in tools/learn2drive/cmd_<name>.cpp and registers itself.
file(GLOB L2D_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/learn2drive/cmd_*.cpp)
add_executable(learn2drive learn2drive/main.cpp learn2drive/options_text.cpp learn2drive/plot_tool.cpp learn2drive/run_check.cpp
  learn2drive/controller_params.cpp
  ${L2D_COMMAND_SOURCES})
target_include_directories(learn2drive PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(learn2drive PRIVATE l2d_bridge Boost::program_options l2d_warnings)
foreach(lib l2d_data l2d_sweep l2d_ring)
  if(TARGET ${lib})
    target_link_libraries(learn2drive PRIVATE ${lib})
  endif()
endforeach()
# The plotting scripts need Debian's python3 (with python3-matplotlib), not another python3 that
# may come first in PATH (e.g. a pyenv one without matplotlib).
find_program(L2D_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT L2D_PYTHON)
  find_program(L2D_PYTHON python3 REQUIRED)
endif()
target_compile_definitions(learn2drive PRIVATE L2D_PYTHON="${L2D_PYTHON}")
