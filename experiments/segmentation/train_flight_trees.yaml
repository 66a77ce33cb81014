# The flight trees (issue #11): flight_tree over all 65 features, flight_bf_tree over the YCbCr subset a
# DSP would run (features.FLIGHT_BF_FEATURES). The paper's four trees stay as train_trees.yaml made them.
# python -m ssa_sim train-tree --config experiments/segmentation/train_flight_trees.yaml
seed: 2009
data_root: ../shared/data/sky
size: 120
n_pixels: 400000
holdout_fraction: 0.1
confidence: 0.05
min_leaf: 100                        # 2000 (the paper's trees) pruned the flight trees to 7 leaves
summary_name: flight_training_summary.json   # training_summary.json describes the paper's trees
# Shares of the sampled pixels. On the validation fold below (docs/segmentation.md) in-proportion shares
# with min_leaf 200 gave the held-out horizon clips IoU 0.34; horizon 0.40 / labelme 0.25 and horizon
# 0.35 / labelme 0.35 (this) gave 0.99 and the best mean over the four validation sets.
sources:
  camvid_train:
    path: camvid/train
    prefixes: [0006R0, 0016E5]       # 0001TP frames are also in camvid/test
    share: 0.15
  ade20k_train:
    path: ade20k_sky/train
    share: 0.15
  horizon_train:
    path: horizon_uav/train          # clips a2-a4, c1-c3, c19, c20, d1, d3, da1 (val: b1, b4, d5, d6)
    share: 0.35
  labelme_train:
    path: labelme_facade/train
    share: 0.35
# The gate (docs/segmentation.md, "The gated flight tree"): frames whose Otsu horizon is close to a
# straight line (feature 69 below the threshold a one-level frame classifier, UAV clip or street photo,
# learns on the training frames) learn their subtree from the UAV clips only. The BF-tree stays ungated:
# gated on feature 70 its validation mean fell (0.820 against 0.825).
trees:
  flight_tree:
    features: flight
    gate: {feature: 69, threshold: 0.029, side: below, sources: {horizon_train: 1.0}}
  flight_bf_tree: {features: flight_bf, min_leaf: 500}   # fewer leaves and features: the DSP budget
# Operating point: two folds. 1: learned without the horizon clips c19 (clear) and d1 (cloudy) and without
# the odd ADE20K train images, scored on those and on camvid/val and labelme_facade/val; 2: without the
# cloudy clips d3 and da1, scored on them. horizon_uav/val and the test splits are never used.
calibration:
  train_sources:
    camvid_train: {path: camvid/train, prefixes: [0006R0, 0016E5], share: 0.15}
    ade20k_train: {path: ade20k_sky/train, stride: 2, offset: 0, share: 0.15}
    horizon_train: {path: horizon_uav/train, groups: [a2, a3, a4, c1, c2, c3, c20, d3, da1], share: 0.35}
    labelme_train: {path: labelme_facade/train, share: 0.35}
  val_sources:
    horizon_c19_d1: {path: horizon_uav/train, groups: [c19, d1]}
    labelme_val: {path: labelme_facade/val}
    camvid_val: {path: camvid/val}
    ade20k_train_odd: {path: ade20k_sky/train, stride: 2, offset: 1, sky_images_only: true}
  extra_folds:
    - train_sources:
        camvid_train: {path: camvid/train, prefixes: [0006R0, 0016E5], share: 0.15}
        ade20k_train: {path: ade20k_sky/train, share: 0.15}
        horizon_train: {path: horizon_uav/train, groups: [a2, a3, a4, c1, c2, c3, c19, c20, d1], share: 0.35}
        labelme_train: {path: labelme_facade/train, share: 0.35}
      val_sources:
        horizon_d3_da1: {path: horizon_uav/train, groups: [d3, da1]}
  m_grid: [-0.2, -0.15, -0.1, -0.05, 0.0, 0.05, 0.1]
