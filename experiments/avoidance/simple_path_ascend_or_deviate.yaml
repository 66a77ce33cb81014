# Issue 13: the helicopter with its state estimate on the simple path (Fig. 10 left), ascending only when
# obstacles fill many directions and steering around what blocks only the path (policies/ascend_or_deviate.py).
base: ../simple_path.yaml
name: simple_path_ascend_or_deviate
description: Helicopter with state, simple path, ascend_or_deviate policy.
ssa:
  policy: ascend_or_deviate
