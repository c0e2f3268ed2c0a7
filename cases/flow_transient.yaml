# Transient injection into a fracture network (SI units): a regular
# orthogonal network of 0.1 mm fractures every 10 m (x, y = 10, 20, ..., 90 m)
# in a 100 m x 100 m domain, 1 m thick, water-filled, the outer boundary held
# at p = 0 (pressures are above the initial reservoir pressure). A well at the centre injects
# 5e-5 m^3/s; its wellbore holds 1e-9 m^3/Pa (about 2 m^3 of water), so its
# pressure builds up over tens of seconds. The steady pressure this rate
# would need is above the 2 MPa limit: the well switches to pressure control
# at 2 MPa and injects less. At t = 150 s it is shut in and the pressure falls
# off as the fracture network drains to the boundary. Run with:
#   hfdem flow cases/flow_transient.yaml --out runs/flow_transient
# well_history.csv: time, well0_pressure, well0_rate, well0_volume, ...
units: SI
domain:
  min: [0 m, 0 m]
  max: [100 m, 100 m]
  thickness: 1 m
fluid:
  viscosity: 1 mPa*s
  density: 1000 kg/m^3
  gravity: 9.81 m/s^2
fractures:
  aperture: 0.1 mm
  sets:
    - type: regular   # y = 10, 20, ..., 90 m
      angle: 0
      spacing: 10 m
      offset: 10 m
    - type: regular   # x = 10, 20, ..., 90 m
      angle: 90
      spacing: 10 m
      offset: 10 m
flow:
  solver: ldlt
  boundary:           # all four sides at p = 0
    xmin: 0 Pa
    xmax: 0 Pa
    ymin: 0 Pa
    ymax: 0 Pa
  wells:
    - position: [50 m, 50 m]   # an intersection
      rate: 5e-5 m^3/s
      pressure_limit: 2 MPa
      storage: 1e-9 m^3/Pa
      shut_in: 150 s
transient:
  compressibility: 4.5e-10 Pa^-1  # water
  scheme: backward_euler
  initial_pressure: 0 Pa
  end_time: 300 s
  time_step: 0.1 s
  time_step_growth: 1.02
  max_time_step: 2 s
