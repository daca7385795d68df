# gazed's configuration for the captures of tests/captures/ (record.sh appends control.socket,
# record.path and calibration.path, which only say where files go). TR394 7's circle.
stabilization:
  mode: jacobian
  target_lab_mm: [2140, -170, 805]
log:
  level: warn
