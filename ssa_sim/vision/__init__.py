"""Sky segmentation (de Croon et al., section 3): per-pixel features, J48-style trees, baselines, data.

Independent of the simulator: nothing here imports the flight code. Modules:
features (the 34 features; flight_features.py: 35-70), baselines (hand-tuned HSV, Otsu, Fisher-RGB adaptive threshold),
datasets (mask folders, LabelMe XML, pre-processing, splits, pixel sampling), augment (roll, exposure,
haze, white balance), and the tree / evaluation / export modules.
"""
