# Issue 5 (case-loader fuzzing): a reference scale of inf (1e306 km) was accepted as positive.
units: {system: normalised, reference: {length: "1e306 km", stress: "1 GPa", density: "1 kg/m^3"}}
particles: {nx: 2, ny: 2}
time: {steps: 1}
