image: ring.pgm
resolution: 0.05
origin: [-45.050000000000004, -36.65, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
