#!/usr/bin/env bash
# The README's main job, given the build folder. Shows the kinematics library on the TR394
# section 7 experiment: the arm at (1300,-98,780,-6.4,-90,0), the target at (2140,-170,805).
set -euo pipefail
build=${1:-build/release}
kin=$build/tools/gazekin/gazekin
loc=1300,-98,780,-6.4,-90,0
target=2140,-170,805
echo "# TR394 7: aim at the target from the experiment's initial pose"
"$kin" aim --loc "$loc" --target "$target"
echo "# the Jacobian of (tilt, pan_left, pan_right) there"
"$kin" jacobian --loc "$loc" --target "$target"
