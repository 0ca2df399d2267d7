# Committed network sources (plain XML written by `learn2drive scenario-sources`) turned into
# SUMO networks with netconvert at build time, for viewing in sumo-gui/netedit. The runs
# themselves generate the same sources for their exact geometry (see bridge/sumo_network.h).
file(GLOB L2D_SCENARIO_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
set(L2D_NETWORKS)
foreach(dir ${L2D_SCENARIO_DIRS})
  if(IS_DIRECTORY ${dir})
    get_filename_component(name ${dir} NAME)
    file(GLOB nod ${dir}/*.nod.xml)
    file(GLOB edg ${dir}/*.edg.xml)
    file(GLOB con ${dir}/*.con.xml)
    if(nod AND edg)
      set(net ${CMAKE_CURRENT_BINARY_DIR}/${name}.net.xml)
      # The single lane has no junction-internal lanes; roads with a merge (a connections file) do.
      if(con)
        set(road_args --connection-files ${con} --no-internal-links false)
      else()
        set(road_args --no-internal-links true)
      endif()
      add_custom_command(OUTPUT ${net}
        COMMAND ${NETCONVERT_EXECUTABLE} --node-files ${nod} --edge-files ${edg} --output-file ${net}
                ${road_args} --no-turnarounds true --offset.disable-normalization true
                --no-warnings true
        DEPENDS ${nod} ${edg} ${con}
        COMMENT "netconvert ${name}")
      list(APPEND L2D_NETWORKS ${net})
    endif()
  endif()
endforeach()
add_custom_target(l2d_networks ALL DEPENDS ${L2D_NETWORKS})
