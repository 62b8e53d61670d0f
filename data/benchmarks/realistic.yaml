# The realistic benchmark set (docs/benchmarks.md, "Realistic maps"): buildings from the ROS
# navigation demos and the Stage worlds, read from the shared data set beside the project
# (../shared/data/maps, see its MANIFEST.md; never copied here). hilbert-bench --map-list reads
# this file; `root` is relative to this file's folder (--maps-root overrides it).
#   map           path under root: a map_server YAML, or a bare image with resolution_m
#   resolution_m  metres per pixel of a bare image (the MANIFEST's world size / image size)
#   start         [x, y] or [x, y, theta] in the map frame; without it the documented default
#                 start (defaultStartPose: the building's main region)
root: ../../../shared/data/maps
maps:
  - name: depot
    map: real/depot.yaml
  - name: warehouse
    map: real/warehouse.yaml
    start: [0.0, 0.0]          # where the demo's robot spawns
  - name: tb3_sandbox
    map: real/tb3_sandbox.yaml
  - name: willow
    map: other/willow-full.pgm
    resolution_m: 0.1
    start: [20.0, 30.0]
  - name: hospital_section
    map: other/hospital_section.png
    resolution_m: 0.0368
  - name: autolab
    map: other/autolab.png
    resolution_m: 0.0247
  - name: cave
    map: other/cave.png
    resolution_m: 0.032
    start: [4.0, 4.0]
