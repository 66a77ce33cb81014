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
