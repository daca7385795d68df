#!/usr/bin/env python3
"""A tiny image tracker feeding gazed (issue 14): the standard library only.

Each observation is one JSON line on gazed's control socket:

  {"cmd": "observe", "t_us": T, "pixel_left": [u, v], "pixel_right": [u, v]}
  {"cmd": "observe", "t_us": T, "lab_mm": [x, y, z]}

T is when the image was taken, on the host's CLOCK_MONOTONIC, in microseconds: take
time.monotonic_ns() // 1000 when the camera exposes (or the frame's arrival minus the camera's
known delay). gazed places the pixels with the head's pose of that moment, so the image's age
does not matter as long as it is within tracker.max_age_ms. Pixels are PhysPixel coordinates
(the image centre at (255, 255), TR259 11). gazed answers each line with a line: its verdict
("accepted", or why it was refused: from_future, older_than_history, out_of_order, too_fast,
gap_too_large, ...).

Here the "tracker" is a stand-in, 30 frames a second, each reported 60 ms after it was taken:
by default a LAB target swinging 100 mm across the line of sight; with --pixels the line
format of pixel observations only (the target reported at the image centres, where the cameras
look: a stand-in that sees nothing, so gazed's estimate just follows its own gaze).

  examples/tracker_client.py --socket /run/gazed/gazed.sock --seconds 10
  examples/tracker_client.py --pixels --seconds 10  # the pixel form of the lines
"""

import argparse
import collections
import json
import math
import socket
import time


def observation(t_us, t_s, lab):
    if lab:
        # The TR394 7 target swinging 100 mm across the line of sight.
        return {"cmd": "observe", "t_us": t_us,
                "lab_mm": [2140.0, -170.0 + 100.0 * math.sin(t_s), 805.0]}
    # A stand-in that sees nothing: the target reported where both cameras look (the image
    # centre, half a pixel of wobble). A real tracker reports where the target is in each
    # image; a fixed offset here would tell gazed the target runs away as the head turns.
    w = 0.5 * math.sin(7.0 * t_s)
    return {"cmd": "observe", "t_us": t_us,
            "pixel_left": [255.0 + w, 255.0], "pixel_right": [255.0 + w, 255.0]}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--socket", default="/run/gazed/gazed.sock")
    p.add_argument("--seconds", type=float, default=10.0)
    p.add_argument("--rate", type=float, default=30.0, help="frames per second")
    p.add_argument("--latency-ms", type=float, default=60.0, help="image to report")
    p.add_argument("--pixels", action="store_true", help="send pixels, not LAB points")
    a = p.parse_args()

    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.connect(a.socket)
    replies = s.makefile("r")
    verdicts = {}
    pending = collections.deque()  # (when to report, the observation)
    start = time.monotonic()
    k = 0
    while time.monotonic() - start < a.seconds:
        # A frame: "the exposure" now, its report latency_ms later.
        now = time.monotonic()
        pending.append((now + a.latency_ms / 1000.0,
                        observation(time.monotonic_ns() // 1000, now - start, not a.pixels)))
        while pending and pending[0][0] <= time.monotonic():
            s.sendall((json.dumps(pending.popleft()[1]) + "\n").encode())
            reply = json.loads(replies.readline())
            v = reply.get("verdict", reply.get("error", "?"))
            verdicts[v] = verdicts.get(v, 0) + 1
        k += 1
        time.sleep(max(0.0, start + k / a.rate - time.monotonic()))
    for v, n in sorted(verdicts.items()):
        print(f"{v:20s} {n}")


if __name__ == "__main__":
    main()
