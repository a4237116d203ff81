# taxis.yaml with the three light-occluding obstacles of ch. 5.3.1: discs of
# diameter 80 on the line 150 units north of the start centre, 80 apart edge
# to edge; the swarm has to ooze through the gaps (fig. 5.5, 5.9).
algorithm: taxis
robots: 20
beta: 2
cadence: 100
noise: {level: 0.02}
steps: 1000000
sample_interval: 10000
beacon: {enabled: true, x: 0, y: 1000}
obstacles: thesis_gaps
