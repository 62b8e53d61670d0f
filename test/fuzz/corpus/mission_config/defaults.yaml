# hilbert_explorer mission settings (hilbert-explore --config FILE); every key is optional
planner: pareto-mcts  # pareto-mcts | mcts-entropy | mcts-weighted | nearest-frontier | explore-lite | greedy-info | frontier-tour
seed: 1  # seeds the laser noise and the planner
coverage_target: 0.99  # stop at this ground-truth coverage, (0, 1]
max_time_s: 1800  # stop after this much simulated time
max_steps: 0  # stop after this many simulator steps (0: no limit)
sim:
  dt_s: 0.05  # simulator step
  scan_rate_hz: 10  # laser scans per second
robot:
  radius_m: 0.2  # the robot's disc footprint
  max_linear_speed_mps: 1
  max_reverse_speed_mps: 0.5
  max_angular_speed_radps: 1.5
laser:
  num_beams: 360
  fov_rad: 6.283185307179586  # field of view (2 pi: all around)
  range_min_m: 0
  range_max_m: 8  # the sensor range (also the map's and the planners')
  range_noise_stddev_m: 0  # Gaussian range noise
  border_is_solid: true  # the map's border stops beams (the robot cannot leave the map)
  dropout_probability: 0  # beams that return nothing
faults:
  nan_fraction: 0  # per beam: NaN or +inf instead of the range, [0, 1]
  beam_count_change_every: 0  # every N-th scan has half the beams (0: never)
  late_fraction: 0  # scans delivered one scan late, out of order, [0, 1]
  pose_jitter_m: 0  # localisation error told to the explorer, per axis, std dev
  pose_jitter_rad: 0  # heading error told to the explorer, std dev
  pose_jitter_correlation_s: 0  # 0: a fresh error every step; else its time constant
  obstacle_count: 0  # obstacles that appear on the robot's path (0: none)
  obstacle_first_s: 10  # when the first may appear, simulated s
  obstacle_every_s: 30  # time between two
  obstacle_size_m: 0.4  # side of the square
  obstacle_ahead_m: 1  # how far along the path ahead of the robot
  obstacle_may_block: false  # false: obstacles always leave a way round
map:
  hinge_spacing_m: 0.25  # BHM hinge lattice
  gamma: 27  # RBF precision, 1/m^2
  kernel_cutoff: 0.001
  prior_variance: 10
  use_bias: false  # a global bias weight (unseen space then reads free)
  em_iterations: 1
  resolution_m: 0.1  # fused-map cells
  free_sample_spacing_m: 0.5  # one free training point per this much beam
view:
  free_max_p: 0.35  # p at or below this is free
  occupied_min_p: 0.6  # p at or above this is occupied
  free_needs_a_beam: true  # for the frontiers a free cell no beam reached is unknown (beam_coverage.h)
  driven_space_passable: true  # paths may pass where the robot has driven (driven_space.h)
  wall_band_m: 0.2  # in-between cells this close to a wall are not unknown
  clearance_margin_m: 0.1  # kept free around the footprint when planning
  passage_margin_m: 0.02  # least margin of a path in a narrow passage
explorer:
  integrate_min_travel_m: 0.2  # integrate a scan after this much travel
  integrate_min_turn_rad: 0.3  # ... or this much turning
  footprint_free_radius_m: 0.2  # the robot's footprint is free space
  fd_memory_decay_per_scan: 0.8  # frontier-dynamics memory decay, [0, 1]
  check_period_s: 1  # a planning cycle at least this often
  safety_lookahead_s: 0.4
  hit_safety_range_m: 1  # raw scan hits this close are checked on the look-ahead arc (0: none)
  tight_lookahead_m: 0.2  # stopped at a jamb, rejoin the path this far ahead (0: never)
  hit_max_deflection_radps: 1  # stopped for a hit, steer round it turning up to this much more or less (0: never)
  spin_timeout_s: 10  # this long in one spot is a spin: back out the way the robot came (0: never)
  spin_max_motion_m: 0.15  # less motion than this over the spin timeout is none
  back_out_m: 1  # a spin backs out this far along the robot's trail
  hit_contact_check: true  # hits next to known walls are checked for contact (the disc and hit_contact_margin_m)
  hit_contact_margin_m: 0.01  # the contact check's margin (a hit lies on a wall cell's face)
  hit_safety_margin_m: 0.03  # kept between the robot's disc and a hit
  hit_mark_memory_s: 3  # a hit that stopped the robot stays an obstacle this long
  progress_timeout_s: 30  # blacklist a goal after this long without progress
  new_obstacle_range_m: 2  # scan hits this close in free space make a cycle now (0: never)
  new_obstacle_min_beams: 3  # ... at least this many of them
  no_return_stops_at_known_walls: true  # a beam that did not return is not used through a known wall
  max_recoveries: 10  # recovery and approach moves in a row before the explorer stops
  stall_timeout_s: 1  # a command held this long without motion is a stall (0: never)
  stall_min_speed_mps: 0.05  # slower commands are not watched for a stall
  stall_max_motion_m: 0.02  # less motion than this over the stall timeout is none
  approach_min_gain_m: 0.3  # an approach move must bring unreachable frontiers this much nearer
  blacklist_radius_m: 0.75
  min_frontier_size_m: 0.5  # smaller frontier clusters are ignored
  frontier_size_counts_wall_band: false  # the wall band at a frontier's ends counts towards its size (off: see frontiers.h)
  approach_radius_m: 0.6  # a frontier is reached from this close
  clearance_cost_weight: 1  # paths keep away from walls
follower:
  cruise_speed_mps: 0.5  # also the speed of the tree's motion primitives
  lookahead_m: 0.5
  max_angular_speed_radps: 1.5
  goal_tolerance_m: 0.1
mcts:
  iterations: 1000  # iterations per plan
  max_plan_s: 0.25  # wall-clock cap per plan (0: none)
  exploration_c: 1  # Pareto UCB weight
  rollout_depth: 3  # random arcs per rollout
  max_tree_depth: 8  # 0: no limit
  reuse_tree: true  # keep the subtree the robot reached
  turn_rates_radps: [-0.6, -0.3, 0, 0.3, 0.6]  # the arcs' turn rates
  action_duration_s: 2  # each arc's duration
  turn_in_place_rad: 1.5707963267948966  # turning on the spot (0: none)
  discount: 0.95
  frontier_weight: 10  # mcts-weighted: entropy + this x frontier dynamics
  min_local_gain_nats_m2: 0.5  # below this the tree's plan counts as nothing (frontier fallback)
  straight_rollout_probability: 0  # rollouts try the straight arc first with this probability
  fallback: nearest-frontier  # the global move's goal: nearest-frontier | explore-lite | greedy-info | frontier-tour
  num_rays: 64  # sensor model rays
  information_resolution_m: 0.2  # sensor model grid
frontier:
  potential_scale: 3  # explore-lite
  gain_scale: 1  # explore-lite
  orientation_scale: 0  # explore-lite (unused, as in explore_lite)
  min_frontier_size_m: 0.75  # explore-lite's own frontier search (size x resolution)
  planner_frequency_hz: 0.33  # explore-lite's timer
  progress_timeout_s: 30  # explore-lite's own progress timeout
  tour_max_viewpoints: 12  # frontier-tour: viewpoints in the tour, nearest by path, [1, 16]
  tour_replan_period_s: 3  # frontier-tour: re-plan the tour this often (0: on events only)
  info_distance_offset_m: 1  # greedy-info: gain / (path + this)
