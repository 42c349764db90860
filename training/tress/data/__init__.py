"""The training dataset: shards of decomposed hairstyles with their k-medoids guides.

shard.py   one hairstyle's arrays on disk (format, float16 policy, atomic writes)
build.py   `tress dataset build`: plan, resumable parallel build, split, dataset card
augment.py the paper's augmentation (mirror x, scale) on shard arrays
loader.py  the torch Dataset training reads (guides and dense strands per hairstyle)
"""
