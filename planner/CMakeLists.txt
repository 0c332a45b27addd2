# The planning library: pure C++ + Eigen. No JSON, HTTP, GL or file I/O in here.
add_library(hexplan_planner STATIC
  core/params.cpp
  geometry/polygon.cpp
  geometry/sector.cpp
  robot/robot.cpp
  terrain/map_spec.cpp
  terrain/terrain.cpp
  terrain/families.cpp
  gait/support_state.cpp
  gait/transition.cpp
  gait/support_states.cpp
  gait/body_sway.cpp
  gait/footholds.cpp
  gait/policies.cpp
  gait/periodic_gait.cpp
  gait/stance.cpp
  gait/swing_reach.cpp
  plan/planner.cpp
  plan/validate.cpp
  plan/fault_proof.cpp
  search/stop.cpp
  plan/gait_chart.cpp
)
target_include_directories(hexplan_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexplan_planner PUBLIC Eigen3::Eigen PRIVATE hexplan_warnings)
