# The README's main job: gazed against its embedded simulator (no devices configured), the
# TR394 section 7 circle experiment. Everything not set here takes its default (gazed.yaml).
stabilization:
  mode: predictive
  target_lab_mm: [2140, -170, 805]   # TR394 7: about 84 cm in front of the head
control:
  socket: /tmp/gazed-demo.sock       # gazectl --socket /tmp/gazed-demo.sock status
calibration:
  path: /tmp/gazed-demo-calibration.yaml
simulator:
  scenario: circle
