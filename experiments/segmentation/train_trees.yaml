# The paper's four J48 trees (section 3.3) trained on the shared real photographs.
# python -m ssa_sim train-tree --config experiments/segmentation/train_trees.yaml [--out DIR]
seed: 2009
data_root: ../shared/data/sky        # relative to the project root; --data-root overrides
size: 120                            # LMimresizecrop to 120 x 120
n_pixels: 250000
holdout_fraction: 0.1                # J48: 90 % to learn, 10 % first-impression test
confidence: 0.05                     # J48 -C
min_leaf: 2000                       # J48 -M
sources:
  camvid_train:
    path: camvid/train
    prefixes: [0006R0, 0016E5]       # 0001TP frames are also in camvid/test: leave them out
  ade20k_train:
    path: ade20k_sky/train
trees:
  hsv_tree: {features: hsv}
  full_tree: {features: all}
  tree_without_y: {features: no_y}
  bf_tree: {features: bf}
# Two augmented copies of every training image (augment.py defaults: roll up to +-45 deg with p 0.5,
# exposure +-1 EV p 0.5, haze up to 0.5 p 0.3, white balance p 0.3). On the two calibration folds
# (docs/segmentation.md) two copies raised the BF-tree's validation IoU by 0.04 over one copy for two
# seeds (0.763 / 0.756 vs 0.719 / 0.729) with the full tree unchanged (0.758 / 0.748 vs 0.767 / 0.736).
augment:
  copies: 2
# Operating point of each tree (threshold shift m * sigma, m > 0 toward precision), chosen on validation
# splits of the TRAINING data only, two folds: learn on CamVid 0016E5 + the even ADE20K train images and
# score on CamVid 0006R0 + the odd ADE20K train images, then the other way round; keep the m with the best
# mean IoU over the four (fold, source) scores. The ADE20K validation images are those with sky
# (sky_images_only): the cross-domain target, ADE20K val, is outdoor scenes, while 63 % of ADE20K train
# are indoor negatives, whose false positives would otherwise decide the operating point.
calibration:
  train_sources:
    camvid_train: {path: camvid/train, prefixes: [0016E5]}
    ade20k_train: {path: ade20k_sky/train, stride: 2, offset: 0}
  val_sources:
    camvid_0006R0: {path: camvid/train, prefixes: [0006R0]}
    ade20k_train_odd: {path: ade20k_sky/train, stride: 2, offset: 1, sky_images_only: true}
  extra_folds:
    - train_sources:
        camvid_train: {path: camvid/train, prefixes: [0006R0]}
        ade20k_train: {path: ade20k_sky/train, stride: 2, offset: 1}
      val_sources:
        camvid_0016E5: {path: camvid/train, prefixes: [0016E5]}
        ade20k_train_even: {path: ade20k_sky/train, stride: 2, offset: 0, sky_images_only: true}
