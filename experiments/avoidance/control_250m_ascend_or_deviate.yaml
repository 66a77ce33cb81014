# Issue 13: the 250 m control with ascend_or_deviate (nothing protrudes at 250 m: it must fly straight).
base: ../control_250m.yaml
name: control_250m_ascend_or_deviate
description: Helicopter with state, simple path at 250 m (control), ascend_or_deviate policy.
ssa:
  policy: ascend_or_deviate
