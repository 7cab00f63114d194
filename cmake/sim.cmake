# ape_sim: the ROS-free simulator (Bullet collision world, Panda kinematics via urdf +
# kdl_parser + orocos KDL, ray-cast RGB-D camera). Included by the top-level CMakeLists.txt
# after the core targets exist; shares its scope.
#
# Bullet: the double-precision build (pkg-config bullet-float64, BT_USE_DOUBLE_PRECISION),
# linked PRIVATE and never included from a public header, so that no other target sees
# Bullet headers with a different btScalar. Do not link the float Bullet into the same binary.
# urdf and kdl_parser are found by the top-level find_package(catkin ... urdf kdl_parser), for
# their headers; their libraries are linked by name, since ${urdf_LIBRARIES} lists urdf's catkin
# dependencies too (roscpp, rosconsole, rostime, ...), which ape_sim does not use.
# ${catkin_LIBRARIES} is not linked. (Debian's liburdf.so itself needs libroscpp at run time.)

find_package(PkgConfig REQUIRED)
pkg_check_modules(APE_BULLET64 REQUIRED IMPORTED_TARGET bullet-float64)
find_package(orocos_kdl REQUIRED)
find_library(APE_URDF_LIBRARY urdf HINTS ${urdf_LIBRARY_DIRS} REQUIRED)
find_library(APE_KDL_PARSER_LIBRARY kdl_parser HINTS ${kdl_parser_LIBRARY_DIRS} REQUIRED)


add_library(ape_sim
  src/sim/panda.cpp
  src/sim/world.cpp
  src/sim/rgbd_camera.cpp
  src/sim/sensor_profile.cpp
  src/sim/simulator.cpp
  src/sim/scene_world.cpp)
target_include_directories(ape_sim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_include_directories(ape_sim SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${urdf_INCLUDE_DIRS}
  ${kdl_parser_INCLUDE_DIRS})

target_link_libraries(ape_sim
  PUBLIC ape_core
  PRIVATE PkgConfig::APE_BULLET64 ${APE_KDL_PARSER_LIBRARY} ${APE_URDF_LIBRARY}
    ${orocos_kdl_LIBRARIES})
set_target_properties(ape_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

list(APPEND APE_BENCH_SOURCES src/tools/bench_sim.cpp)
list(APPEND APE_BENCH_LIBRARIES ape_sim)
list(APPEND APE_INSTALL_TARGETS ape_sim)
