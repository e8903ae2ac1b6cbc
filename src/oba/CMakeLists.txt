# One static library per layer of the architecture, in dependency order:
#   geometry  <- collision
#   qp        (stands alone)
#   world     (bodies, shapes, materials: what a scene is made of)
#   scene     (JSON scene files -> world)
#   io        (glTF, trajectory, statistics)
#   sim       (the frame: free flight, position update, momentum and acceleration QPs)
#   api       (the public API: oba::Scene, oba::Simulation, the version; docs/library.md)
# (util/ is header-only.)
foreach(layer geometry collision qp world scene io sim api)
  add_subdirectory(${layer})
endforeach()
