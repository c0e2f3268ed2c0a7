# Steady flow in a 3-D discrete fracture network (SI units): a 20 m cube of
# rock with two regular sets (bedding planes z = 2.5, 7.5, 12.5, 17.5 m of
# 0.2 mm, vertical joints x = 5, 15 m of 0.1 mm) and six oblique discs and
# rectangles of 0.1-0.3 mm, one of which (a small disc) meets nothing and is
# reported as isolated. Water; a head difference of 10 m (98.1 kPa) from the
# face xmin to the face xmax, the other faces closed, and a well injecting
# 1e-5 m^3/s on the oblique disc through the centre. The network is the pipe
# network of the trace midpoints (docs/flow.md, "3-D networks"). Run with:
#   hfdem flow cases/flow_3d.yaml --out runs/flow_3d
units: SI
domain:
  min: [0 m, 0 m, 0 m]
  max: [20 m, 20 m, 20 m]
fluid:
  viscosity: 1 mPa*s
  density: 1000 kg/m^3
  gravity: 9.81 m/s^2
fractures:
  aperture: 0.1 mm
  sets:
    - type: regular          # bedding: z = 2.5, 7.5, 12.5, 17.5 m
      normal: [0, 0, 1]
      spacing: 5 m
      offset: 2.5 m
      aperture: 0.2 mm
    - type: regular          # joints: x = 5, 15 m
      normal: [1, 0, 0]
      spacing: 10 m
      offset: 5 m
    - type: list
      fractures:
        - {shape: disc, centre: [10 m, 10 m, 10 m], normal: [1, 1, 0], radius: 6 m, aperture: 0.3 mm}
        - {shape: disc, centre: [4 m, 14 m, 6 m], normal: [0, 1, 1], radius: 4 m}
        - {shape: disc, centre: [16 m, 5 m, 14 m], normal: [1, -1, 1], radius: 5 m}
        - {shape: rectangle, centre: [10 m, 16 m, 10 m], normal: [0, 1, 0.3], axis: [1, 0, 0],
           length: [24 m, 6 m]}
        - {shape: rectangle, centre: [12 m, 4 m, 4 m], normal: [0.2, 1, 0], axis: [0, 0, 1],
           length: [5 m, 3 m], aperture: 0.15 mm}
        - {shape: disc, centre: [10 m, 2 m, 10 m], normal: [0, 1, 0], radius: 1 m}   # isolated
flow:
  solver: ldlt
  # pipe_spacing: 1 m      # refine the network (docs/flow.md): 3241 nodes, inflow 2.67e-4 m^3/s
                           # instead of 1.84e-4 with one node per trace
  boundary:
    xmin: {head: 10 m}
    xmax: {head: 0 m}
  wells:
    - position: [10 m, 10 m, 10 m]   # on the disc through the centre (attach: fracture)
      rate: 1e-5 m^3/s
