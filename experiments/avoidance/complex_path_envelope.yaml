# Issue 13: the fixed wing (one-way link, no state on the camera side) on the complex path with the envelope
# policy (policies/envelope.py): climb while theta_r < theta_lim, turn away otherwise, slow down near obstacles.
base: ../complex_path_fixed_wing.yaml
name: complex_path_envelope
description: Fixed wing, no state (one-way link), complex path, envelope policy.
ssa:
  policy: envelope
