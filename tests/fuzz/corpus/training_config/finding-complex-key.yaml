# trav Œrain fonents every fie)ld.
network:
  backbone: resnet18
  inpu:t_channels: rgb+geometry
  feature_dim: 17
  base_width: 2
  bev_rows: 300
? bev_col0s: 300
  #sh)ypes: 8
  : the pclua