# Issue 13: the fixed wing (one-way link, no state on the camera side) on the simple path with the envelope
# policy (policies/envelope.py): climb while theta_r < theta_lim, turn away otherwise, slow down near obstacles.
base: ../simple_path_fixed_wing.yaml
name: simple_path_envelope
description: Fixed wing, no state (one-way link), simple path, envelope policy.
ssa:
  policy: envelope
