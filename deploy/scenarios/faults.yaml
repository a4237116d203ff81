# beta = 2 at 20 robots through a day of trouble (README "Faults on purpose"):
# bursty radio loss throughout, a partition through the swarm's centroid that
# heals, one robot killed and restarted, one frozen for a while, and a robot
# whose left wheel runs at half speed.
robots: 20
steps: 100000
beta: 2
faults:
  - {at: 0, kind: loss, model: bursty, rate: 0.1, burst: 4, id: radio}
  - {at: 20000, duration: 5000, kind: partition, line: {angle: 90}}
  - {at: 40000, duration: 10000, kind: kill, robot: 3}
  - {at: 60000, duration: 2000, kind: freeze, robot: 7}
  - {at: 70000, kind: wheel, robot: 11, side: left, factor: 0.5}
  - {at: 90000, kind: clear, target: radio}
