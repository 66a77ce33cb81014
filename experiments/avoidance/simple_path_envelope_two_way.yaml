# Issue 13: the envelope policy over the two-way link: the autopilot sends its attitude estimate to the
# camera, which projects the true horizon (condition with_state); no attitude window.
base: simple_path_envelope.yaml
name: simple_path_envelope_two_way
description: Fixed wing, two-way link (camera projects the true horizon), simple path, envelope policy.
condition: with_state
ssa:
  fixed_wing:
    link: two_way
