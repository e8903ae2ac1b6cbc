# One static library per layer of the architecture, in dependency order:
#   geometry  <- collision
#   qp        (stands alone)
#   world     (bodies, shapes, materials: what a scene is made of)
#   scene     (JSON scene files -> world)
#   io        (glTF, trajectory, statistics)
#   sim       (the frame: free flight, position update, momentum and acceleration QPs)
# (util/ is header-only.)
foreach(layer geometry collision qp world scene io sim)
  add_subdirectory(${layer})
endforeach()
