# Issue 13: the helicopter with its state estimate on the complex path (Fig. 10 right), ascend_or_deviate.
base: ../complex_path.yaml
name: complex_path_ascend_or_deviate
description: Helicopter with state, complex path, ascend_or_deviate policy.
ssa:
  policy: ascend_or_deviate
