#!/usr/bin/env bash
# The README's main job, given the build folder: gazed against its simulator on ptys (the
# embedded default when no hardware is configured) on the TR394 section 7 circle experiment,
# live status on screen, the measured gaze error at the end. DEMO_SECONDS sets the length.
set -euo pipefail
build=${1:-build/release}
seconds=${DEMO_SECONDS:-60}
here=$(cd "$(dirname "$0")/.." && pwd)

echo "# TR394 7: the arm at (1300,-98,780,-6.4,-90,0), the target at (2140,-170,805) mm"
"$build/tools/gazekin/gazekin" aim --loc 1300,-98,780,-6.4,-90,0 --target 2140,-170,805
echo "# gazed on the simulated circle for ${seconds} s (gazectl --socket /tmp/gazed-demo.sock status, in another terminal)"
"$build/daemon/gazed" --config "$here/config/demo.yaml" --duration "$seconds"
