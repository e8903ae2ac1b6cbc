# One static library per layer of the architecture, in dependency order:
#   geometry  <- collision
#   qp        (stands alone)
#   world     (bodies, shapes, materials: what a scene is made of)
#   scene     (JSON scene files -> world)
#   io        (glTF, trajectory, statistics)
#   sim       (the frame: free flight, position update, momentum and acceleration QPs)
foreach(layer geometry collision qp world scene io sim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
