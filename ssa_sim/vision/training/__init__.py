"""`train-tree`: config.py (the YAML's models, feature sets, gate checks) and train.py (mask folders ->
pixel samples -> J48 trees -> model files, with the operating point chosen on validation folds)."""
