# trav train on a CPU: the paper's losses and schedule shape, shrunk to run in minutes on a few cores.
# Read by trav::learning::loadTrainingConfig (include/trav/learning/TrainingConfig.h documents every field).
#   trav train --data BEV_DIR... --config configs/cpu.yaml --out MODEL_DIR
# Differences from configs/paper.yaml: ResNet-18 at half width, 16 epochs of at most 50 batches (four drives of
# 100 frames give ~80 an epoch) with early stopping, E = 4, smaller K-means levels and queues, fewer pixels per
# batch, a larger learning rate for the short run. RGB + geometry input: on four test drives never trained on, RGB
# alone scored AUROC 0.33-0.62 and RGB + geometry 0.83-0.91 (docs/BENCHMARKS.md, "Which cpu.yaml"). Not the
# paper's: loss.colour_invariance 1, because a forward camera colours only a third of the BEV while the wheels'
# prototypes always come from coloured cells (test worlds never trained on: offroad-winter AUROC 0.794 -> 0.876,
# paved 0.887 -> 0.878, offroad-summer 0.885 -> 0.878; docs/BENCHMARKS.md, "Colour the camera did not see"). It
# runs the network twice per step.
network:
  backbone: resnet18
  input_channels: rgb+geometry
  feature_dim: 16
  base_width: 32
  bev_rows: 300
  bev_cols: 300
  resolution: 0.2
loss:
  tau: 0.05
  sigma: 0.1
  negative_prototypes: 16
  cluster_counts: [10, 20, 50]
  min_samples_per_prototype: 4
  queue_capacity: 4096
  kmeans_iterations: 10
  recluster_every_steps: 25
  pixels_per_class: 256
  warmup_epochs: 4
  use_contrast: true
  use_cluster: true
  use_unlabel: true
  colour_invariance: 1
augmentation:
  flips: true
  rotations: true
  brightness: 0.2
  contrast: 0.2
training:
  epochs: 16
  batch_size: 4
  learning_rate: 5.0e-4
  poly_power: 0.9
  weight_decay: 0.0
  train_fraction: 0.6
  # The last 10 % of each folder's training frames validate after every epoch (losses.csv val_auroc); the run
  # stops after 3 epochs without a gain and keeps the latest of the best epochs.
  validation_fraction: 0.1
  early_stopping_patience: 3
  seed: 1
  max_steps_per_epoch: 50
  checkpoint_every_epochs: 1
  threads: 0
