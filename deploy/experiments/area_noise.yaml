# Thesis figure 4.57 (ch. 4.4.4): "the direct influence of noise on the
# connections does not seem to have a substantial influence on the area
# estimators", as the area itself is not much changed by noise. Every source
# together, 20 robots, beta 2, 100,000 steps, 5 runs (as 4.53-4.56).
title: "area and its two estimators against noise (n = 20, beta = 2)"
base: ../scenarios/default.yaml
set: {robots: 20, beta: 2, cadence: 100, sample_interval: 1000}
zip:
  noise.level: [0, 0.02, 0.05, 0.1]
  noise.ir: [0, 0.02, 0.05, 0.1]
seeds: 1-5
steps: 100000
measures: [area, area_packed, area_upper]
windows:
  connected: final
  area: whole
  area_packed: whole
  area_upper: whole
quick: {seeds: [1], steps: 3000}
