# libFuzzer targets (test/fuzz/), built only with -DAPE_FUZZ=ON and clang by
# scripts/test_sanitizers.sh, which also sets the sanitizer flags of the whole build
# (-fsanitize=address,undefined,fuzzer-no-link): the libraries are instrumented for coverage,
# the fuzz targets add libFuzzer's main (-fsanitize=fuzzer). Included by the top-level
# CMakeLists.txt after the libraries and tests; shares its scope.
#
# The targets of ROS messages (belief, image, cloud) link the nodes layer's belief message and
# sensor decoding (src/nodes/belief_message.cpp, sensor_decoding.cpp, compiled once as
# ape_fuzz_messages) against the generated message headers and roscpp's serialisation only; the
# ROS nodes are not built.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "APE_FUZZ=ON needs clang (libFuzzer): CC=clang CXX=clang++")
endif()

set(APE_FUZZ_MSG_INCLUDE ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
set(APE_FUZZ_TARGETS)

# The nodes layer's belief message and sensor decoding against the generated headers and
# roscpp's serialisation, compiled once for the message targets and fuzz_seeds.
add_library(ape_fuzz_messages OBJECT src/nodes/belief_message.cpp src/nodes/sensor_decoding.cpp)
target_include_directories(ape_fuzz_messages PUBLIC ${APE_INCLUDE})
target_include_directories(ape_fuzz_messages SYSTEM PUBLIC ${APE_FUZZ_MSG_INCLUDE}
  ${roscpp_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS})
target_link_libraries(ape_fuzz_messages PUBLIC ape_config ${roscpp_LIBRARIES})
add_dependencies(ape_fuzz_messages ${PROJECT_NAME}_generate_messages_cpp)

# ape_fuzz_target(<name> <sources>... [MESSAGES]): test/fuzz/<name>.cpp plus the sources.
function(ape_fuzz_target name)
  cmake_parse_arguments(F "MESSAGES" "" "" ${ARGN})
  add_executable(${name} test/fuzz/${name}.cpp ${F_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${APE_INCLUDE})
  target_compile_definitions(${name} PRIVATE APE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} ape_config)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  if(F_MESSAGES)
    target_link_libraries(${name} ape_fuzz_messages)
  endif()
  set(APE_FUZZ_TARGETS ${APE_FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()

ape_fuzz_target(fuzz_objects)
ape_fuzz_target(fuzz_scene)
ape_fuzz_target(fuzz_config)
ape_fuzz_target(fuzz_sensor)
target_link_libraries(fuzz_sensor ape_sim)
ape_fuzz_target(fuzz_belief MESSAGES)
ape_fuzz_target(fuzz_image MESSAGES)
ape_fuzz_target(fuzz_cloud MESSAGES)

# The seeds of the message targets (a program, not a fuzzer).
add_executable(fuzz_seeds test/fuzz/fuzz_seeds.cpp)
target_compile_definitions(fuzz_seeds PRIVATE APE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fuzz_seeds ape_fuzz_messages)

# What scripts/test_sanitizers.sh builds, as one make goal each (one goal per target would
# check the build system once per target).
add_custom_target(ape_fuzz_all DEPENDS ${APE_FUZZ_TARGETS} fuzz_seeds)
set(APE_SANITIZE_TESTS test_core test_pomcp test_search test_pose test_hierarchy test_sim
  test_perception test_camera_model)
add_custom_target(ape_sanitize_tests)
foreach(t ${APE_SANITIZE_TESTS})
  if(TARGET ${t})
    add_dependencies(ape_sanitize_tests ${t})
  endif()
endforeach()
