# The default scenario: 20 robots, beta = 2, every key of SPEC.md section 1 at
# its default. Units: distances in units, time in steps.
robots: 20
steps: 100000
seed: 1
mode: lockstep          # lockstep | realtime
step_ms: 10             # realtime: wall milliseconds per step at time_scale 1
time_scale: 1.0         # realtime: 2 runs twice as fast as the wall clock
algorithm: beta         # basic | alpha | beta
alpha: 6
beta: 2
cadence: 100            # steps between two broadcasts of a robot
comm_range: 40          # radio range R, centre to centre
ir_range: 8             # avoidance range, centre to centre (R/5)
body_radius: 2
speed: 0.01             # units per step
turn_rate: 1            # degrees per step, on the spot
reverse_steps: 50
coherence_cadences: 10  # disconnected longer than 10 cadences: declared split
sample_interval: 1000   # steps between two rows of metrics.csv / poses.csv
check_interval: 100     # steps between two connectivity checks
start_radius: 0         # start disc radius; 0 = chosen from the swarm size
noise:
  level: 0.02           # sets message_loss, light and actuator unless set apart
  ir: 0                 # IR false readings per sensor per step (SPEC.md 2.3)
clock:                  # clock perturbation [chosen]: a round is lengthened or
  probability: 0.1      # shortened by up to max_steps with this probability
  max_steps: 10
initial_poses: []       # optional [[x, y, theta_degrees], ...], one per robot
beacon: {enabled: false, x: 0, y: 1000}
obstacles: []           # [{disc: [x, y, r]}, {polygon: [[x, y], ...]}] or thesis_gaps
faults: []              # the fault timeline (not implemented in this version)
wake_every_step: false  # lockstep debug: wake every agent at every step
