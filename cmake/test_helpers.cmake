# How the package registers its tests (included by the top-level CMakeLists.txt inside
# if(CATKIN_ENABLE_TESTING), before the tests).
#
# Each helper registers through catkin -- which adds a ctest test that runs the test with
# --return-code, so that its exit status counts, and a run_tests_* target -- and appends the
# test's files to the manifest ${APE_TEST_MANIFEST} (one "target<TAB>kind<TAB>file" a line,
# files relative to the package). scripts/count_results.py checks against it that every test
# source in test/ is registered and that every registered test left its results; a
# registration that catkin drops silently (no GTest, say) stops the configure here.
set(APE_TEST_MANIFEST ${CMAKE_CURRENT_BINARY_DIR}/ape_tests.tsv)
file(WRITE ${APE_TEST_MANIFEST} "")

function(_ape_test_manifest target kind)
  foreach(f ${ARGN})
    if(f MATCHES "\\.(cpp|cc|h|py|test)$")
      file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/${f})
      file(APPEND ${APE_TEST_MANIFEST} "${target}\t${kind}\t${rel}\n")
    endif()
  endforeach()
endfunction()

# What every test binary is given: the package's headers and APE_SOURCE_DIR, the package's
# folder (config/, urdf/, test/data/).
function(_ape_test_target target)
  target_include_directories(${target} PRIVATE ${APE_INCLUDE})
  target_compile_definitions(${target} PRIVATE APE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

# ape_add_gtest(target sources...): a gtest binary without a roscore.
function(ape_add_gtest target)
  catkin_add_gtest(${target} ${ARGN})
  if(NOT TARGET ${target})
    message(FATAL_ERROR "catkin_add_gtest did not create the test ${target} (GTest not found?)")
  endif()
  _ape_test_target(${target})
  _ape_test_manifest(${target} gtest ${ARGN})
endfunction()

# ape_add_rostest_gtest(target launch sources...): a gtest binary run by rostest from launch,
# with catkin's include folders (it talks to ROS).
function(ape_add_rostest_gtest target launch)
  add_rostest_gtest(${target} ${launch} ${ARGN})
  if(NOT TARGET ${target})
    message(FATAL_ERROR "add_rostest_gtest did not create the test ${target} (GTest not found?)")
  endif()
  _ape_test_target(${target})
  target_include_directories(${target} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${target} ${catkin_LIBRARIES})
  _ape_test_manifest(${target} rostest_gtest ${ARGN})
  _ape_test_manifest(${target} rostest ${launch})
endfunction()

# ape_add_rostest(launch [DEPENDENCIES targets...]): one more launch file of a rostest.
function(ape_add_rostest launch)
  add_rostest(${launch} ${ARGN})
  _ape_test_manifest(rostest rostest ${launch})
endfunction()

# ape_add_pyunit(name script [ARGS arg...]): a Python test that writes JUnit XML to the path
# given by --junit (run through catkin like the others; its exit status counts too).
function(ape_add_pyunit name script)
  cmake_parse_arguments(PY "" "" "ARGS" ${ARGN})
  string(REPLACE ";" " " extra "${PY_ARGS}")
  set(xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-${name}.xml)
  catkin_run_tests_target("pyunit" ${name} "pyunit-${name}.xml"
    COMMAND "${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/${script} --junit ${xml} ${extra}"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  _ape_test_manifest(${name} pyunit ${script})
endfunction()
