# Couples controllers to engines: scenarios, the SUMO (libsumo / libtraci) and Euler engines, the
# co-simulation loop and its outputs. SHARED so the self-registering scenarios and engines are kept.
add_library(l2d_bridge SHARED
  cosim.cpp
  engine.cpp
  euler_engine.cpp
  lead_profile.cpp
  manifest.cpp
  metrics.cpp
  platoon_metrics.cpp
  platoon_scenario.cpp
  ring_scenario.cpp
  run.cpp
  scenario.cpp
  flow_scenarios.cpp
  summary.cpp
  sumo_engine.cpp
  sumo_file.cpp
  sumo_gui_engine.cpp
  sumo_network.cpp
  sumocfg.cpp
  timeseries_writer.cpp
  timespace_sink.cpp
  progress_sink.cpp
)
target_include_directories(l2d_bridge PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(l2d_bridge PUBLIC l2d_common l2d_controller PRIVATE SUMO::libsumocpp SUMO::libtracicpp Boost::headers ZLIB::ZLIB l2d_warnings)
