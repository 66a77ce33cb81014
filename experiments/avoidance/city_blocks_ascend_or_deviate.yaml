# Issue 13: the large city (city_blocks.yaml) with ascend_or_deviate.
base: city_blocks.yaml
name: city_blocks_ascend_or_deviate
description: Helicopter with state across the procedural city, ascend_or_deviate policy.
ssa:
  policy: ascend_or_deviate
