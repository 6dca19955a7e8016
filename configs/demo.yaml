# trav train for the README's main command (scripts/demo.sh): the paper's losses and schedule shape on a
# network and run small enough to train in about two minutes on a 2-core CPU. Not for results: use
# configs/cpu.yaml (CPU) or configs/paper.yaml (the paper's values) for those.
# Read by trav::learning::loadTrainingConfig (include/trav/learning/TrainingConfig.h documents every field).
# loss.colour_invariance 1 as in configs/cpu.yaml (the demo's eval AUROC 0.854 -> 0.872, 1 min 26 s -> 1 min 52 s:
# docs/BENCHMARKS.md, "Colour the camera did not see").
network:
  backbone: resnet18
  input_channels: rgb+geometry
  feature_dim: 16
  base_width: 8
  bev_rows: 300
  bev_cols: 300
  resolution: 0.2
loss:
  tau: 0.05
  sigma: 0.1
  negative_prototypes: 8
  cluster_counts: [4, 8, 16]
  queue_capacity: 2048
  kmeans_iterations: 10
  recluster_every_steps: 10
  pixels_per_class: 256
  warmup_epochs: 4
  colour_invariance: 1
augmentation:
  flips: true
  rotations: true
  brightness: 0.2
  contrast: 0.2
training:
  epochs: 8
  batch_size: 4
  learning_rate: 2.0e-3
  poly_power: 0.9
  weight_decay: 0.0
  train_fraction: 0.6
  seed: 1
  max_steps_per_epoch: 20
  checkpoint_every_epochs: 1
  threads: 0
