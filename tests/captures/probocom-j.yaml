# gazed's configuration for the captures of tests/captures/ (record.sh appends control.socket,
# record.path and calibration.path, which only say where files go). The joint-circle's target,
# VAL polled for its joint angles (J), made a pose with arm.*'s forward kinematics (issue 13).
val:
  protocol: probocom
  probocom_request: J
stabilization:
  mode: predictive
  target_lab_mm: [2140, -170, 805]
log:
  level: warn
