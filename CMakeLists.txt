cmake_minimum_required(VERSION 3.0.2)
project(uav_explorer)

find_package(catkin REQUIRED COMPONENTS
  message_generation
  std_msgs
  geometry_msgs
  nav_msgs
  octomap_msgs
)

catkin_python_setup()

add_message_files(FILES
  Processed.msg
  RegionGrid.msg
  Coverage.msg
  Collision.msg
  Counter.msg
  Decision.msg
)
add_service_files(FILES
  SaveMap.srv
  PlanPath.srv
)
generate_messages(DEPENDENCIES std_msgs geometry_msgs nav_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs nav_msgs octomap_msgs)

file(GLOB UAV_EXPLORER_SCRIPTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} scripts/*)
catkin_install_python(PROGRAMS ${UAV_EXPLORER_SCRIPTS}
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY launch config rviz urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB UAV_EXPLORER_ROSTESTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} test/rostest/*.test)
  foreach(T ${UAV_EXPLORER_ROSTESTS})
    add_rostest(${T})
  endforeach()
  # the pytest suite (test/unit) under `catkin_make run_tests` too, its JUnit XML beside the rostests'
  # (PYTEST_ADDOPTS narrows it, e.g. -m "not integration"). The devel space's Python folder is named
  # here: a workspace's cached environment leaves it out when it did not exist at the first cmake run.
  catkin_run_tests_target("pytest" "unit" "pytest-unit.xml"
    COMMAND "env PYTHONPATH=${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION} ${PYTHON_EXECUTABLE} -m pytest -q ${PROJECT_SOURCE_DIR}/test/unit -p no:cacheprovider --junit-xml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-unit.xml"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
