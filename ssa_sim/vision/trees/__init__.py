"""J48-style sky trees: learning (WEKA's pruning ported), the flat array form, model files.

j48.py        J48Tree: sklearn growing + J48 collapse and pessimistic pruning; inference, to_dict
pruning.py    WEKA's error estimate, collapse() and prune() on mutable nodes
flat.py       FlatTree (preorder arrays), apply_flat, the threshold shift of section 3.3
model_file.py load_tree / tree_from_dict: the versioned JSON, validated
arff.py       write_arff, for cross-checks with WEKA
plot.py       draw_tree (matplotlib)
"""
