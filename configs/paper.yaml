# trav train: the method paper's settings (section III-C, Implementation Details). Read by
# trav::learning::loadTrainingConfig (include/trav/learning/TrainingConfig.h documents every field; a
# missing field keeps its default, an unknown one is an error).
#   trav train --data BEV_DIR... --config configs/paper.yaml --out MODEL_DIR [--device cuda]
# Values the paper gives: ResNet-34, 300 x 300 BEV at 0.2 m, 60 epochs, batch 4, Adam, lr 1e-4 with
# polynomial decay, tau 0.05, lambda = min(1, epoch / 60), K-means levels 50 / 100 / 500, 60 / 40 split.
# Values it does not give (chosen here): feature_dim, sigma, negative_prototypes (r), queue size, the
# pixels sampled per batch, the poly power, the re-clustering interval. Meant for a GPU.
network:
  backbone: resnet34          # resnet18 | resnet34 (paper)
  input_channels: rgb         # rgb (paper) | rgb+geometry (adds heights, density, observed, coloured)
  feature_dim: 16             # D
  base_width: 64              # standard ResNet widths
  bev_rows: 300
  bev_cols: 300
  resolution: 0.2             # [m]
loss:
  tau: 0.05                   # eq. 5 and 7
  sigma: 0.1                  # eq. 10, PSA perturbation
  negative_prototypes: 32     # r of eq. 7
  cluster_counts: [50, 100, 500]   # eq. 6; scaled down while a queue holds < 4 k samples
  min_samples_per_prototype: 4
  queue_capacity: 8192        # rows of Q_trav and of Q_untrav each
  kmeans_iterations: 20
  recluster_every_steps: 100
  pixels_per_class: 512       # pixels sampled per batch and class (bounds memory)
  warmup_epochs: 60           # E of lambda = min(1, epoch / E)
  use_contrast: true          # the loss terms (Table II ablations: L1, L2, L3); at least one
  use_cluster: true
  use_unlabel: true
augmentation:
  flips: true
  rotations: true             # 90-degree turns (labels follow)
  brightness: 0.2             # colour jitter, RGB only
  contrast: 0.2
training:
  epochs: 60
  batch_size: 4
  learning_rate: 1.0e-4
  poly_power: 0.9             # lr = lr0 (1 - step / steps)^power
  weight_decay: 0.0
  train_fraction: 0.6         # first 60 % of each drive's frames (time order) train, the rest test
  seed: 1
  max_steps_per_epoch: 0      # 0 = every training frame
  checkpoint_every_epochs: 1
  threads: 0                  # 0 = LibTorch's default
