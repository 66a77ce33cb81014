"""Sky segmentation (de Croon et al., section 3): per-pixel features, J48-style trees, baselines, data.

Independent of the simulator: nothing here imports the flight code. The public entry points are
segmenter.py (Segmenter, load_segmenter, the shipped model names) and registry.py (make_segmenter: what
the simulation calls). By idea:

features/    the 70 features: what each is (spec.py, the exact recipes) and their numpy code
trees/       J48-style trees: learning with WEKA's pruning, the flat form, model files, ARFF, plots
cgen/        the C99 export of a tree and its features (templates/*.c), compiling and calling it
training/    `train-tree`: its configuration and the pipeline from mask folders to model files
datasets.py  mask folders, LabelMe XML, pre-processing, splits, pixel sampling
augment.py   roll, exposure, haze, white balance
baselines.py hand-tuned HSV, Otsu, Fisher-RGB adaptive threshold
evaluate.py  `eval-seg`: confusion counts, scores, precision-recall curves, the report
models/      the shipped trees (JSON)
"""
