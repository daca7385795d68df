# gazed configuration (installed as /etc/gazed/gazed.yaml).
#
# Every key is listed with its default value: this file loads to exactly the declared defaults
# (tests/config checks it). docs/config.md has the table of every key with its type, bounds,
# unit and whether `systemctl reload gazed` (SIGHUP) may change it; keys marked "restart" below
# need a restart. Unknown keys and bad values are refused, all at once, with their line.
# Check a file without running it:  gazed --check-config /etc/gazed/gazed.yaml
#
# Units are in the key names: mm, deg, dps (deg/s), ms, hz, s. Relative paths are taken from the
# folder of this file.

# The VAL II controller's serial line (TR394 4; bytes in PROTOCOLS.md).
val:
  device: ""                 # restart. tty of the VAL line, e.g. /dev/ttyS0; "" = simulated VAL
  baud: 9600                 # restart. a standard termios rate
  data_bits: 8               # restart. 5..8
  parity: none               # restart. none | even | odd
  stop_bits: 1               # restart. 1 | 2
  flow_control: none         # restart. none | rtscts | xonxoff
  reopen_backoff_ms: [100, 5000]  # restart. a vanished line is retried after 100 ms, doubling to 5 s
  protocol: robotalk         # restart. robotalk (VAL pushes, 0.1 unit) | probocom (polled, integers)
  poll_hz: 15                # probocom request rate, 1..50 (TR394 4: about 15 Hz)
  reply_timeout_ms: 250      # restart. probocom: no reply after this long is a timeout
  probocom_request: L        # restart. probocom: ask for L (location) or J (joints, through arm.*)
  joint_step_deg: 0.1        # restart. VAL's rounding of P/J joints (one decimal); the gate allows it

# The head's motor controller: all three axes on one line (device), or one controller per axis
# (tilt, left and right instead of device). All empty: simulated motors.
motors:
  device: ""                 # restart. e.g. /dev/ttyS1
  tilt: ""                   # restart. per-axis form: the tilt controller's line
  left: ""                   # restart. per-axis form: the left pan controller's line
  right: ""                  # restart. per-axis form: the right pan controller's line
  baud: 9600                 # restart. the serial settings apply to every motor line
  data_bits: 8               # restart
  parity: none               # restart
  stop_bits: 1               # restart
  flow_control: none         # restart
  reopen_backoff_ms: [100, 5000]  # restart
  buffer_size: 8             # restart. the controller's input buffer (one more overflows it)
  in_flight: 4               # restart. unanswered commands allowed per controller, <= buffer_size
  readback_hz: 5             # P angle read-backs per axis per second; 0 = dead reckoning only
  reply_timeout_ms: 250      # restart. no reply after this long: query and reset the window
  limits:                    # never commanded beyond these
    tilt_deg: [-40, 40]      # [min, max]
    pan_deg: [-60, 60]       # [min, max], each pan
    velocity_dps: 90         # |velocity| of any axis
    acceleration_dps2: 1000  # |change of commanded velocity| per second
  delay_ms: 20               # motor delay used in the prediction horizon (TR394 8)
  dead_time_ms: 0            # from a command's execution to the axis following it
  timing: learned            # learned (identified online, delay_ms and dead_time_ms the prior) | configured
  dead_time_range_ms: [0, 60]  # [min, max] of the identified dead time
  lag_range_ms: [2, 80]      # [min, max] of the identified lag

# Head geometry and the TOOL that VAL reports locations of.
head:
  profile: tr394             # restart. tr394 | tr394-text | tr259 | a head file path (ERRATA.md)
  tool: nulltool             # restart. nulltool | flange_tool | [X, Y, Z, O, A, T] (mm, deg)

# The Puma's forward kinematics for VAL precision points (P frames: joint angles); all restart.
# docs/kinematics.md says which values of the rochester-lab table are measured, which inferred.
arm:
  model: rochester-lab       # rochester-lab | puma560 (Corke) | custom (needs dh)
  dh: ~                      # custom: 6 rows [d_mm, a_mm, alpha_deg, offset_deg, sign]
  base: ~                    # LAB from the DH base, [X, Y, Z, O, A, T] relative (zeros: identity)
  t6: ~                      # the DH end frame relative to T6, as a TOOL (rochester-lab: NULLTOOL)

# What the cameras fix and how (TR394 5-7).
stabilization:
  mode: predictive           # predictive | differencing (TR394 5) | jacobian (TR394 6); bumpless
  target_lab_mm: [2140, -170, 805]         # the LAB point (TR394 7's target)
  target_velocity_lab_mm_s: [0, 0, 0]      # a moving target's LAB velocity
  window: 10                 # samples between the two differenced locations (TR394 6.2), 2..255
  send_every: 4              # differencing/jacobian: a command every n samples (TR394 "threshold")
  pid_input: desired_velocity  # differencing/jacobian: desired_velocity | velocity_error
  pid:                       # TR394 5: m = Kg (Kp e + Ki sum c^(n-k) e_k + Kd (e_n - e_n-1) / dt)
    tilt: {kp: 1.5, ki: 0.1, kd: 0.5, c: 0.46, kg: 0.58}   # TR394 7's tilt gains
    pan: {kp: 1.0, ki: 0.1, kd: 0.5, c: 0.46, kg: 0.58}    # TR394 7's pan gains
  bumpless_tau_ms: 200       # after a mode switch the command blends into the new mode's
  restart_gap_ms: 500        # a longer gap between VAL samples restarts history and filter
  range_margin_deg: 1        # the stabilizer slows to a stop this far inside motors.limits
  residual_gate_deg: 0.04    # a sample that would move the gaze this far off the prediction waits
  predictive:                # the predictive method (docs/config.md "Predictive parameters")
    position: {alpha: 0.784, beta: 0.384, gamma: 0.032}   # g-h-k filter, fading memory theta 0.6
    rotation: {alpha: 0.657, beta: 0.2295, gamma: 0.0135} # the same on the orientation, theta 0.7
    feedback_gain_per_s: 15  # rate added per radian of angle error, 1/s
    readback_gain: 1         # share of a read-back's disagreement taken at once, 0..1
    send_every: 1            # a command every n samples
    maneuver:                # a second, faster filter for changes of motion (docs/stabilization.md)
      enabled: true          # use, per part, the filter whose recent predictions were the closer
      position: {alpha: 0.957125, beta: 0.8555625, gamma: 0.1373125}  # fading memory theta 0.35
      rotation: {alpha: 0.957125, beta: 0.8555625, gamma: 0.1373125}  # the same, orientation
      memory: 0.9            # score = memory score + (1 - memory) residual^2, 0..1

# A target streamed by an image tracker (`observe`, docs/daemon.md "Target stream").
tracker:
  filter_theta: 0.7          # point filter's fading-memory discount across the line of sight
  filter_degree: 3           # 2: constant acceleration, 3: constant jerk
  depth_theta: 0.85          # the discount along the line of sight (stereo depth is noisier)
  stale_after_ms: 300        # no observation for this long: status says target_stale
  coast_ms: 200              # predicted at full motion this long past the last image, then
  stop_ms: 500               # decelerated to rest over this long (held at the last estimate)
  max_rate_hz: 120           # observations accepted per second, sustained
  burst: 4                   # observations accepted at once above the rate
  max_future_ms: 2           # an image time this far after now is refused
  max_age_ms: 500            # an image older than this (or than the history) is refused
  max_gap_mm: 5              # pixels: rays passing farther apart are refused
  compensate_latency: true   # false: an observation counts as of its arrival (comparison)

watchdog:
  stream_timeout_ms: 250     # no VAL sample for this long: every axis is stopped

# The control socket that gazectl talks to.
control:
  socket: /run/gazed/gazed.sock   # restart
  socket_mode: 0660               # restart. octal, with its leading 0
  max_line_bytes: 65536           # restart. longest request line
  max_clients: 16                 # restart. simultaneous connections
  max_watch_hz: 50                # restart. fastest status stream a watch client may ask for

record:
  path: ""                   # restart. a gazecap file of all serial traffic; "" = no capture

log:
  level: info                # restart. trace | debug | info | warn | error | critical | off
  status_interval_s: 60      # restart. a status line in the log this often; 0 = never

calibration:
  path: /var/lib/gazed/calibration.yaml   # restart. zero offsets written by `gazectl zero`

realtime:
  sched_fifo_priority: 0     # restart. 1..99 = SCHED_FIFO (gazed.service allows up to 50); 0 = off
  lock_memory: false         # restart. mlockall at start

# The simulated world, used for the VAL side when val.device is "" (and for the motors when
# they have no line).
simulator:
  scenario: circle           # restart. circle (TR394 7) | circle-swing | sweep-y | sweep-o | step | random | moving-target
  seed: 1                    # restart. same seed, same run
  motor_lag_ms: 20           # restart. simulated motors' first-order velocity lag
  motor_dead_time_ms: 0      # restart. simulated motors' dead time after an execution
  motor_warmup_s: 0          # restart. lag and dead time drift to the warm values; 0 = no drift
  motor_warm_lag_ms: 20      # restart
  motor_warm_dead_time_ms: 0  # restart
