cmake_minimum_required(VERSION 3.16)
project(virtual_finishing LANGUAGES CXX)

# Release with -O3 unless the caller asks for something else.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS roscpp rosbag std_msgs std_srvs geometry_msgs visualization_msgs rosgraph_msgs
  tf2_ros tf2_msgs message_generation)
find_package(Eigen3 REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenMP REQUIRED)

add_message_files(FILES
  ContactEvent.msg
  ContactEvents.msg
  MapLayer.msg
  MediaState.msg
  SensorContact.msg
  SensorContacts.msg
  SensorSamples.msg
  SensorSummary.msg
  SceneLayout.msg
  SurfaceLoad.msg
  SurfaceMap.msg
)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES vf_dem vf_sensor vf_predict
  CATKIN_DEPENDS roscpp rosbag std_msgs std_srvs geometry_msgs visualization_msgs rosgraph_msgs tf2_ros
    tf2_msgs message_runtime
)

# ---- ROS-free core: Eigen, assimp, yaml-cpp, OpenMP; never roscpp ----
add_library(vf_dem
  src/dem/bodies.cpp
  src/dem/body_order.cpp
  src/dem/clump_builder.cpp
  src/dem/contact_forces.cpp
  src/dem/fingerprint.cpp
  src/dem/fluid_forces.cpp
  src/dem/integrator.cpp
  src/dem/lost_bodies.cpp
  src/dem/mass_properties.cpp
  src/dem/materials.cpp
  src/dem/media_config.cpp
  src/dem/media_shape.cpp
  src/dem/mesh.cpp
  src/dem/mesh_body.cpp
  src/dem/mesh_grid.cpp
  src/dem/neighbor_list.cpp
  src/dem/number_text.cpp
  src/dem/scene.cpp
  src/dem/settings.cpp
  src/dem/space_filling_order.cpp
  src/dem/state_file.cpp
  src/dem/simulation.cpp
  src/dem/wall_contacts.cpp
  src/dem/wall_proximity.cpp
  src/dem/yaml_reader.cpp
)
target_include_directories(vf_dem PUBLIC include ${EIGEN3_INCLUDE_DIR})
target_link_libraries(vf_dem PUBLIC yaml-cpp assimp::assimp OpenMP::OpenMP_CXX)
# -fno-semantic-interposition: otherwise the engine's own helpers (drift, kick) are called
# through the PLT, as if another library could replace them, and are never inlined.
target_compile_options(vf_dem PRIVATE -Wall -Wextra -fno-semantic-interposition)

# Virtual experiments (calibration tests, bowl fill), also ROS-free.
add_library(vf_experiments
  src/experiments/bowl_fill.cpp
  src/experiments/contact_stream.cpp
  src/experiments/drop_test.cpp
  src/experiments/experiment.cpp
  src/experiments/flow_profile.cpp
  src/experiments/incline.cpp
  src/experiments/machine.cpp
  src/experiments/machine_setup.cpp
  src/experiments/pendulum.cpp
)
target_link_libraries(vf_experiments PUBLIC vf_dem)
target_compile_options(vf_experiments PRIVATE -Wall -Wextra)

# The emulated wireless force sensor (SPEC 7) and the roughness predictor (SPEC 9), ROS-free.
foreach(core sensor predict)
  file(GLOB sources CONFIGURE_DEPENDS src/${core}/*.cpp)
  if(sources)
    add_library(vf_${core} ${sources})
    target_link_libraries(vf_${core} PUBLIC vf_dem)
    target_compile_options(vf_${core} PRIVATE -Wall -Wextra)
  endif()
endforeach()

# The diagnosis (sim vs real: locate, explain, model), ROS-free; its DEM stage runs experiments.
file(GLOB diagnose_sources CONFIGURE_DEPENDS src/diagnose/*.cpp)
add_library(vf_diagnosis ${diagnose_sources})
target_link_libraries(vf_diagnosis PUBLIC vf_experiments vf_sensor vf_predict)
target_compile_options(vf_diagnosis PRIVATE -Wall -Wextra)
foreach(tool diagnose diagnose_generate)
  add_executable(vf_${tool} src/tools/${tool}.cpp)
  target_link_libraries(vf_${tool} vf_diagnosis)
  target_compile_definitions(vf_${tool} PRIVATE VF_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endforeach()

# ROS-free command-line tools of the cores.
if(EXISTS ${PROJECT_SOURCE_DIR}/src/tools/fit_power_law.cpp)
  add_executable(vf_fit_power_law src/tools/fit_power_law.cpp)
  target_link_libraries(vf_fit_power_law vf_predict)
endif()

# ---- ROS side: conversions and markers (one place), the nodes, the offline runner, bag tools ----
add_library(vf_ros src/nodes/conversions.cpp src/nodes/markers.cpp)
target_include_directories(vf_ros PUBLIC ${catkin_INCLUDE_DIRS} ${CATKIN_DEVEL_PREFIX}/include)
target_link_libraries(vf_ros PUBLIC vf_experiments vf_sensor vf_predict vf_diagnosis ${catkin_LIBRARIES})
add_dependencies(vf_ros ${PROJECT_NAME}_generate_messages_cpp)
target_compile_options(vf_ros PRIVATE -Wall -Wextra)

foreach(node dem_simulator force_sensor roughness_predictor)
  add_executable(${node} src/nodes/${node}_node.cpp)
  target_link_libraries(${node} vf_ros)
endforeach()
add_executable(session_markers src/nodes/marker_node.cpp)
target_link_libraries(session_markers vf_ros)
add_executable(diagnosis_markers src/nodes/diagnosis_markers_node.cpp)
target_link_libraries(diagnosis_markers vf_ros)

# Offline runner: the whole session in one process, writes results and the session bag.
add_executable(vf_run src/runner/run_experiment.cpp)
target_link_libraries(vf_run vf_ros)
target_compile_definitions(vf_run PRIVATE VF_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
foreach(tool predict_bag import_sensor_log)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/runner/${tool}.cpp)
    add_executable(vf_${tool} src/runner/${tool}.cpp)
    target_link_libraries(vf_${tool} vf_ros)
    target_compile_definitions(vf_${tool} PRIVATE VF_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  endif()
endforeach()

# ---- Benchmark (bench/, not a test) ----
if(EXISTS ${PROJECT_SOURCE_DIR}/bench/bench_spheres.cpp)
add_executable(vf_bench_spheres bench/bench_spheres.cpp)
target_link_libraries(vf_bench_spheres vf_dem)
endif()

# ---- Tests ----
if(CATKIN_ENABLE_TESTING)
  set(VF_TESTS
    test_materials
    test_contact_law
    test_mesh_contact
    test_process_fluid
    test_mass_properties
    test_mesh_body
    test_media_shapes
    test_state_file
    test_conservation
    test_pile_and_disc
    test_timestep_and_stability
    test_determinism
    test_wall_lists
    test_wall_escape
    test_machine_run
    test_calibration
  )
  foreach(t ${VF_TESTS})
    catkin_add_gtest(${t} test/${t}.cpp WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    target_link_libraries(${t} vf_experiments gtest_main)
    target_compile_definitions(${t} PRIVATE VF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
  foreach(core sensor predictor)
    set(t test_${core})
    if(EXISTS ${PROJECT_SOURCE_DIR}/test/${t}.cpp)
      catkin_add_gtest(${t} test/${t}.cpp WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
      string(REPLACE predictor predict lib ${core})
      target_link_libraries(${t} vf_${lib} gtest_main)
      target_compile_definitions(${t} PRIVATE VF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    endif()
  endforeach()
  catkin_add_gtest(test_diagnose test/test_diagnose.cpp WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  target_link_libraries(test_diagnose vf_diagnosis gtest_main)
  target_compile_definitions(test_diagnose PRIVATE VF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  find_package(rostest REQUIRED)
  add_rostest(test/sessions.test DEPENDENCIES dem_simulator force_sensor roughness_predictor session_markers vf_run
              vf_predict_bag vf_import_sensor_log)
  catkin_add_gtest(test_runner_cli test/test_runner_cli.cpp WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  target_include_directories(test_runner_cli PRIVATE ${catkin_INCLUDE_DIRS} ${CATKIN_DEVEL_PREFIX}/include)
  add_dependencies(test_runner_cli ${PROJECT_NAME}_generate_messages_cpp)
  target_link_libraries(test_runner_cli vf_ros ${catkin_LIBRARIES} gtest_main)
  target_compile_definitions(test_runner_cli PRIVATE VF_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VF_RUN="$<TARGET_FILE:vf_run>")
  add_dependencies(test_runner_cli vf_run)
  catkin_add_gtest(test_media_message test/test_media_message.cpp WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  target_include_directories(test_media_message PRIVATE ${catkin_INCLUDE_DIRS} ${CATKIN_DEVEL_PREFIX}/include)
  add_dependencies(test_media_message ${PROJECT_NAME}_generate_messages_cpp)
  target_link_libraries(test_media_message vf_ros ${catkin_LIBRARIES} gtest_main)
endif()
