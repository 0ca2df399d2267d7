# Support libraries of the tools (data loaders, calibration), then the learn2drive binary.
foreach(lib data train sweep)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/CMakeLists.txt)
    add_subdirectory(${lib})
  endif()
endforeach()

# Each subcommand lives in tools/learn2drive/cmd_<name>.cpp and registers itself.
file(GLOB L2D_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/learn2drive/cmd_*.cpp)
add_executable(learn2drive learn2drive/main.cpp learn2drive/options_text.cpp ${L2D_COMMAND_SOURCES})
add_dependencies(learn2drive l2d_git_version)
target_include_directories(learn2drive PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(learn2drive PRIVATE l2d_bridge Boost::program_options l2d_warnings)
foreach(lib l2d_data l2d_sweep)
  if(TARGET ${lib})
    target_link_libraries(learn2drive PRIVATE ${lib})
  endif()
endforeach()
target_compile_definitions(learn2drive PRIVATE L2D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
