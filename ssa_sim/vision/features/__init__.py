"""The per-pixel sky features, numpy backend: what each one is (spec.py), how it is computed.

spec.py       feature numbers, names, sets and the exact recipes (the contract of numpy and C)
keys.py       integer-key rules: a test `feature <= t` as `key <= bound` (both backends)
compute.py    compute_features / feature_planes of whole images (the entry point)
frame.py      Frame: one image's intermediates and features 1-34 (patch.py: the 5x5 window ones)
flight.py     FlightFrame: features 35-70 (Otsu, order statistics, wide windows)
thresholds.py threshold_test: the numpy tree walk's tests on a Frame
"""
