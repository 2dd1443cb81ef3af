# A small, fast study used by the CLI tests.
name: small test study
model:
  parameter_set: sun_hu_2003
  overrides:
    T_h: 50 N m
solver:
  hbm:
    harmonics: 5
    omega_range: [0.8, 1.1]
  linear:
    points: 60
outputs: [X_sd1, X_rd1]
studies:
  - name: error
    parameter: e
    values: [0.2, 2.0]
  - name: grid
    solver: {hbm: {enabled: false}}
    grid:
      T_h: {values: [50, 500]}
      khat: {range: {start: 0.0, stop: 0.2, num: 2}}
    outputs: [X_sd1]
report:
  output: report
  pdf: true
