image: campus-2.pgm
resolution: 0.05
origin: [-12.450000000000001, -1.8, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
