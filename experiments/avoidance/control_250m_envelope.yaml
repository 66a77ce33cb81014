# Issue 13: the fixed wing's 250 m control with the envelope policy (no turn-away, no slow-down expected).
base: ../control_250m_fixed_wing.yaml
name: control_250m_envelope
description: Fixed wing, no state (one-way link), simple path at 250 m (control), envelope policy.
ssa:
  policy: envelope
