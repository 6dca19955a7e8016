image: map.pgm
resolution: 0.2
origin: [-1.5, 2, 0.3]
negate: 1
occupied_thresh: 0.9
free_thresh: 0.1
mode: scale
