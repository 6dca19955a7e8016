# trav traversability model (trav::learning); weights in weights.pt
format: trav-model/1
backbone: resnet18
input_channels: rgb+geometry
channel_names: [r, g, b, height_max, height_min, height_mean, log_density, observed, coloured]
feature_dim: 16
base_width: 32
bev_rows: 300
bev_cols: 300
resolution: 0.2
weights: weights.pt
weights_bytes: 14452638
weights_fnv1a64: 488f00f2eba9f027
torch_version: 1.13.0
