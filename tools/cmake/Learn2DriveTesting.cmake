# Headless Learn2Drive runs as ctest tests of a user's project (installed with the package and
# included by find_package(Learn2Drive) whenever the bridge component is found):
#
#   learn2drive_add_test(NAME <name> [COMMAND <command>] [ARGS <option>...] [OUT <dir>]
#                        [EXPECT_EXIT <code>] [WORKING_DIRECTORY <dir>] [LABELS <label>...]
#                        [TIMEOUT <seconds>])
#
# adds the test <name>, which runs `learn2drive <command> <option>... --out <dir>` with the
# installed binary (the imported target Learn2Drive::learn2drive) and passes when it exits with
# <code>:
#   COMMAND            the learn2drive command, `run` by default (any that takes --out: sweep,
#                      reproduce, ring-benchmark, platoon-benchmark, ...)
#   ARGS               its options, as on the command line; relative paths are taken from
#                      WORKING_DIRECTORY. Not --out: OUT gives it.
#   OUT                the output folder, ${CMAKE_CURRENT_BINARY_DIR}/learn2drive_tests/<name> by
#                      default (a relative one is below ${CMAKE_CURRENT_BINARY_DIR}). One in the
#                      build tree is the test's own and emptied before each run; one elsewhere
#                      follows `run`'s rule (its outputs replaced, other files kept, an earlier
#                      run's outputs this one does not write included)
#   EXPECT_EXIT        the exit code that passes, 0 by default. learn2drive's codes: 0 done, 1 an
#                      internal or engine error, 2 bad input (nothing written), 3 a collision,
#                      130 interrupted. EXPECT_EXIT 3 tests that a scenario does collide.
#   WORKING_DIRECTORY  ${CMAKE_CURRENT_SOURCE_DIR} by default, so that `--sumocfg my.sumocfg` names
#                      the scenario beside the CMakeLists.txt
#   LABELS, TIMEOUT    ctest's test properties of the same names
# A failing test prints the exit code it got and the one expected; learn2drive's own messages are
# in the test's output (ctest --output-on-failure).
include_guard(GLOBAL)

function(learn2drive_add_test)
  cmake_parse_arguments(PARSE_ARGV 0 L2D "" "NAME;COMMAND;OUT;EXPECT_EXIT;WORKING_DIRECTORY;TIMEOUT" "ARGS;LABELS")
  if(L2D_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "learn2drive_add_test: unknown argument(s) ${L2D_UNPARSED_ARGUMENTS} "
                        "(known: NAME COMMAND ARGS OUT EXPECT_EXIT WORKING_DIRECTORY LABELS TIMEOUT)")
  endif()
  if("${L2D_NAME}" STREQUAL "")
    message(FATAL_ERROR "learn2drive_add_test: NAME is required")
  endif()
  if(NOT TARGET Learn2Drive::learn2drive)
    message(FATAL_ERROR "learn2drive_add_test(${L2D_NAME}): the target Learn2Drive::learn2drive is not defined "
                        "(find_package(Learn2Drive) with the bridge component first)")
  endif()
  if(NOT DEFINED L2D_COMMAND)
    set(L2D_COMMAND run)
  endif()
  if(NOT DEFINED L2D_EXPECT_EXIT)
    set(L2D_EXPECT_EXIT 0)
  elseif(NOT L2D_EXPECT_EXIT MATCHES "^[0-9]+$" OR L2D_EXPECT_EXIT GREATER 255)
    message(FATAL_ERROR "learn2drive_add_test(${L2D_NAME}): EXPECT_EXIT '${L2D_EXPECT_EXIT}' is not an exit code (0-255)")
  endif()
  math(EXPR L2D_EXPECT_EXIT "${L2D_EXPECT_EXIT}")  # 02 -> 2, as the exit code reads
  foreach(arg IN LISTS L2D_ARGS)
    if(arg STREQUAL "--out" OR arg MATCHES "^--out=")
      message(FATAL_ERROR "learn2drive_add_test(${L2D_NAME}): give the output folder as OUT, not --out in ARGS")
    endif()
  endforeach()
  if("${L2D_OUT}" STREQUAL "")
    set(L2D_OUT learn2drive_tests/${L2D_NAME})
  endif()
  cmake_path(ABSOLUTE_PATH L2D_OUT BASE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} NORMALIZE)
  if("${L2D_WORKING_DIRECTORY}" STREQUAL "")
    set(L2D_WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
  # An OUT in the build tree is the test's own: the script empties it before each run, so that no
  # output of an earlier run stays beside this one's (run itself keeps what it does not write, an
  # earlier timeseries.csv under --no-timeseries, for example). An OUT elsewhere is left to run's rule.
  cmake_path(IS_PREFIX CMAKE_BINARY_DIR "${L2D_OUT}" NORMALIZE out_in_build_tree)
  # The command goes into a script, each word a bracket argument, so that no option is re-split or
  # re-quoted on the way (a path with spaces or semicolons stays one word); the binary's path is
  # resolved when the script is generated.
  set(words "[==[$<TARGET_FILE:Learn2Drive::learn2drive>]==] [==[${L2D_COMMAND}]==]")
  foreach(arg IN LISTS L2D_ARGS)
    string(APPEND words " [==[${arg}]==]")
  endforeach()
  string(APPEND words " [==[--out]==] [==[${L2D_OUT}]==]")
  # One script per test: two names that make the same identifier ("a.b", "a_b") get their own.
  string(MAKE_C_IDENTIFIER "${L2D_NAME}" script_name)
  string(MD5 name_hash "${L2D_NAME}")
  string(SUBSTRING "${name_hash}" 0 8 name_hash)
  string(APPEND script_name "_${name_hash}")
  set(script ${CMAKE_CURRENT_BINARY_DIR}/learn2drive_tests/${script_name}.cmake)
  set(clean "")
  if(out_in_build_tree)
    set(clean "file(REMOVE_RECURSE [==[${L2D_OUT}]==])\n")
  endif()
  file(GENERATE OUTPUT ${script} CONTENT
"# Generated by learn2drive_add_test(${L2D_NAME}).
${clean}execute_process(COMMAND ${words} RESULT_VARIABLE rc)
if(NOT rc STREQUAL \"${L2D_EXPECT_EXIT}\")
  message(FATAL_ERROR \"learn2drive ${L2D_COMMAND} exited with '\${rc}', expected ${L2D_EXPECT_EXIT} (outputs: ${L2D_OUT})\")
endif()
")
  add_test(NAME ${L2D_NAME} COMMAND ${CMAKE_COMMAND} -P ${script} WORKING_DIRECTORY ${L2D_WORKING_DIRECTORY})
  if(L2D_LABELS)
    set_tests_properties(${L2D_NAME} PROPERTIES LABELS "${L2D_LABELS}")
  endif()
  if(L2D_TIMEOUT)
    set_tests_properties(${L2D_NAME} PROPERTIES TIMEOUT ${L2D_TIMEOUT})
  endif()
endfunction()
