# `clastic fem` on a bad input (test fem.cli_bad_input_exit_code): a face the 2-D mesh does not
# have. Exit code 2 and the message names file:line, key, value and the allowed faces.
mesh: {dim: 2}
material: {model: linear_elastic}
boundary:
  - {face: z1, kind: pressure, value: 1.0e5}
