# The default scenario: 20 robots, beta = 2, every key (deploy/scenario/keys.hpp) at
# its default. Units: distances in units, time in steps.
robots: 20
steps: 100000
seed: 1
mode: lockstep          # lockstep | realtime
step_ms: 10             # realtime: wall milliseconds per step at time_scale 1
time_scale: 1.0         # realtime: 2 runs twice as fast as the wall clock
answer_timeout: 30      # lockstep: wall seconds without an answer before an agent is given up
                        # as hung (robot_hung, its process killed); frozen agents are excused
algorithm: beta         # basic | alpha | beta | localisation | taxis | concentric
                        # | radial | axis | evolution (robot_agent/README.md)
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
sample_interval: 1000   # steps between two rows of metrics.csv
check_interval: 100     # steps between two connectivity checks
pose_interval: 100      # steps between two poses of poses.csv (replays, movies, MCAP); unset: check_interval
start_radius: 0         # start disc radius; 0 = chosen from the swarm size
noise:
  level: 0.02           # sets message_loss, light and actuator unless set apart
  ir: 0                 # IR false readings per sensor per step (robot_agent/README.md, noise)
  # message_loss, light, actuator: each overrides level when set (default: level)
readings:               # readings of the thesis where it is silent [chosen]; each
                        # default is the behaviour of earlier versions
  back_turn: ccw        # ccw: BACK turns by +180 degrees | random: the side drawn per BACK
  spin_discards_decision: true  # true: a round ending while avoidance holds the motors
                        # loses its decision | false: its BACK / RANDOM runs once avoidance lets go
  clock_perturbation_share: 0.1  # share of rounds lengthened or shortened (was clock.probability)
  clock_perturbation_steps: 10   # by up to this many steps, below cadence (was clock.max_steps)
  actuator_noise: per_step       # a fresh actuator error each step | per_manoeuvre: one per change of wheel speeds
  lost_after_rounds: 1  # a neighbour counts as lost after this many rounds unheard
  message_loss: per_delivery     # one loss draw per receiver | per_broadcast: all receivers or none
  sensor_noise: per_reading      # IR and light flip with p per step | per_decision: p per cadence
                        # | false_positive: off turns on with p per step, on is never hidden
  beta_count: shared    # BACK when nShared <= beta | shared_plus_one: when nShared + 1 <= beta
  shared_among: current # nShared over this round's list | remaining: over last and this round's
  neighbour_map: round  # lists of this round's messages | persistent: also unheard neighbours' last
  random_turn: degree_rise  # RANDOM when k > lastK | new_id: an id never heard | reappearing_id
                        # | after_back: k > lastK after a BACK (reconnecting)
  timeout_steps: 0      # 0: neighbours by rounds | N: listed until unheard for N steps (>= cadence)
  spin: on_spot         # avoidance SPIN on the spot | arc: at the turn rate while going forward
initial_poses: []       # optional [[x, y, theta_degrees], ...], one per robot
beacon: {enabled: false, x: 0, y: 1000}
view: {pose_interval: 10}  # swarm view: steps between two live poses, sent only while a viewer listens
obstacles: []           # [{disc: [x, y, r]}, {polygon: [[x, y], ...]}] or thesis_gaps
faults: []              # the fault timeline: see faults.yaml and README "Faults on purpose"
wake_every_step: false  # lockstep debug: wake every agent at every step
record_mcap: false  # write RUN_DIR/run.mcap (Foxglove) when the run ends
agent_command: robot_agent  # each robot's program and its arguments (robot_agent/README.md), e.g. [neighbour_keeper, --k, 4]
# Algorithm-specific keys (robot_agent/README.md; [chosen] where the thesis is silent).
group_betas: [7, 3, 1]  # concentric: beta per group, group = id mod 3; [7, 1]:
                        # group 0 (a third) at 7, the other two thirds at 1
radial_preset: topology_a  # radial: topology_a (each group prefers the next,
                        # cyclically) | topology_b (chain 0-1-2, group 1
                        # preferred by both) | custom (give beta_matrix)
radial_betas: [7, 3, 1] # radial presets: own group, preferred group, other group
# beta_matrix: [[7, 3, 1], [1, 7, 3], [3, 1, 7]]  # radial, custom: [own group][lost robot's group]
speed_ratio: 10         # axis: > 0 red robots at speed / s; < 0 the others at speed / |s|; 0 none
evolution:              # evolution: the genotype-phenotype mechanism (robot_agent/core/evolution.hpp)
  genome: []            # integers 0..100, the same in every robot
  tf_count: 10          # transcription factors; TF1..TF6 are structural
  promoter_threshold: 10  # a base below this starts a gene of 10 bases
  max_genes: 100
  expression_rate: 0.1  # an active gene adds base#10 / 100 x this to its TF
  decay: 0.01           # subtracted from every TF each round (clamped at 0)
  diffusion_threshold: 0.1  # TFs above it diffuse ...
  diffusion_fraction: 0.2   # ... giving this fraction, shared among the neighbours
  switch_threshold: 0.05    # TF1-TF2 speed, TF3-TF4 beta, TF5-TF6 red: pair difference to switch
  speed_step: 0.1       # speed factor change per round, within [speed_min, speed_max] x speed
  speed_min: 0.1
  speed_max: 1.0
  beta_step: 1          # beta change per round, within [beta_min, beta_max]; starts at beta
  beta_min: 1
  beta_max: 10
