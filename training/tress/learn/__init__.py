"""Training and measuring the model (docs/training.md, docs/model.md).

train.py        Trainer, TrainConfig, checkpoints and load_model
evaluate.py     `tress eval`: the paper's tables on the test split
exact_blend.py  `tress fit-exact`: the exact-guide blend's sharpness
style_fit.py    `tress fit-styles`: the style prior fitted on the training hairstyles
"""
