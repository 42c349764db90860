"""Training and measuring the model (docs/training.md, docs/model.md).

config.py       TrainConfig and EvalConfig (torch-free: the CLI reads their defaults)
train.py        Trainer, checkpoints and load_model
evaluate.py     `tress eval`: the paper's tables on the test split
report.py       eval.json and eval.md
exact_blend.py  `tress fit-exact`: the exact-guide blend's sharpness
style_fit.py    `tress fit-styles`: the style prior fitted on the training hairstyles
"""
